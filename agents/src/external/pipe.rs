//! A child process spoken to in lines: a writer thread feeds its stdin and a
//! reader thread splits its stdout into lines, so that a child which stops
//! reading or writing is a timeout here, never a blocked harness. The child
//! is always reaped: `close` (and `Drop`) ends its input, gives it a grace
//! period to exit, then kills it and waits for it.

use std::fs::File;
use std::io::{self, BufRead, BufReader, Read, Write};
use std::process::{Child, ChildStdout, Command, ExitStatus, Stdio};
use std::sync::mpsc::{self, Receiver, RecvTimeoutError, Sender};
use std::time::{Duration, Instant};

/// The longest line read from a child (bytes): a control is about 100.
pub const MAX_LINE: usize = 1 << 20;

/// Why no line came.
#[derive(Debug)]
pub enum ReadError {
    /// Nothing within the timeout.
    Timeout,
    /// The child closed its output (it exited, most likely).
    Closed,
    /// A line longer than [`MAX_LINE`].
    TooLong,
    /// Reading its output failed.
    Io(io::Error),
}

/// A running child with line-based I/O.
pub struct LineChild {
    process: Child,
    input: Option<Sender<Vec<u8>>>,
    lines: Receiver<Result<Vec<u8>, ReadError>>,
}

impl LineChild {
    /// Starts `argv` (program first) with its stderr going to `stderr`.
    pub fn spawn(argv: &[String], stderr: File) -> io::Result<LineChild> {
        let (program, args) = argv.split_first().ok_or_else(|| io::Error::other("empty command"))?;
        let mut process = Command::new(program)
            .args(args)
            .stdin(Stdio::piped())
            .stdout(Stdio::piped())
            .stderr(Stdio::from(stderr))
            .spawn()?;
        let mut stdin = process.stdin.take().expect("stdin is piped");
        let stdout = process.stdout.take().expect("stdout is piped");
        let (input, to_write) = mpsc::channel::<Vec<u8>>();
        // Neither thread is joined: a child's own children can hold the pipes
        // open after it is killed. Each ends when its pipe does.
        std::thread::spawn(move || {
            for bytes in to_write {
                if stdin.write_all(&bytes).and_then(|_| stdin.flush()).is_err() {
                    break;
                }
            }
        });
        let (sender, lines) = mpsc::channel();
        std::thread::spawn(move || read_lines(stdout, sender));
        Ok(LineChild { process, input: Some(input), lines })
    }

    /// The child's process id.
    pub fn id(&self) -> u32 {
        self.process.id()
    }

    /// Queues `bytes` for the child's input; false if its input is closed.
    pub fn send(&self, bytes: Vec<u8>) -> bool {
        self.input.as_ref().is_some_and(|i| i.send(bytes).is_ok())
    }

    /// The next line of the child's output, without its newline.
    pub fn read_line(&self, timeout: Duration) -> Result<Vec<u8>, ReadError> {
        match self.lines.recv_timeout(timeout) {
            Ok(line) => line,
            Err(RecvTimeoutError::Timeout) => Err(ReadError::Timeout),
            Err(RecvTimeoutError::Disconnected) => Err(ReadError::Closed),
        }
    }

    /// The exit status, if the child exits within `wait`.
    pub fn exit_status(&mut self, wait: Duration) -> Option<ExitStatus> {
        let deadline = Instant::now() + wait;
        loop {
            match self.process.try_wait() {
                Ok(Some(status)) => return Some(status),
                Ok(None) if Instant::now() < deadline => std::thread::sleep(Duration::from_millis(2)),
                _ => return None,
            }
        }
    }

    /// Closes the child's input, waits up to `grace` for it to exit, then
    /// kills it; either way it is reaped.
    pub fn close(&mut self, grace: Duration) {
        self.input = None;
        if self.exit_status(grace).is_none() {
            let _ = self.process.kill();
            let _ = self.process.wait();
        }
    }
}

impl Drop for LineChild {
    fn drop(&mut self) {
        self.close(Duration::ZERO);
    }
}

/// Sends each line of `stdout` to `lines` until it closes, a line is too
/// long, or the receiver is gone.
fn read_lines(stdout: ChildStdout, lines: Sender<Result<Vec<u8>, ReadError>>) {
    let mut reader = BufReader::new(stdout);
    loop {
        let mut line = Vec::new();
        match reader.by_ref().take(MAX_LINE as u64 + 1).read_until(b'\n', &mut line) {
            Ok(0) => return,
            Ok(_) => {
                let complete = line.last() == Some(&b'\n');
                if complete {
                    line.pop();
                } else if line.len() > MAX_LINE {
                    let _ = lines.send(Err(ReadError::TooLong));
                    return;
                }
                if lines.send(Ok(line)).is_err() || !complete {
                    return;
                }
            }
            Err(e) => {
                let _ = lines.send(Err(ReadError::Io(e)));
                return;
            }
        }
    }
}
