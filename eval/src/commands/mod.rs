//! One module per subcommand of `drbench` (`main.rs` only dispatches).

pub mod bench;
pub mod compare;
pub mod dataset;
pub mod model;
pub mod model_text;
pub mod oracle;
pub mod run;
pub mod study;

/// The cores this machine offers (1 if it cannot say): what `bench` runs
/// "on all cores" and what `run.json` records.
pub fn cores() -> usize {
    std::thread::available_parallelism().map(|n| n.get()).unwrap_or(1)
}
