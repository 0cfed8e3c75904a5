//! One module per subcommand of `drbench` (`main.rs` only dispatches).

pub mod bench;
pub mod compare;
pub mod dataset;
pub mod model;
pub mod model_text;
pub mod oracle;
pub mod run;
pub mod study;
