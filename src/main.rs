//! `truckride`: the command-line shell over the library. Parses arguments, calls the
//! library, prints; every error exits with code 2 and a message that names the problem,
//! after removing any temporary output file. Standard output closed early (`| head`)
//! ends the program quietly, by SIGPIPE, as Unix tools end.

mod cli;

use std::io::Write;
use std::process::ExitCode;

fn main() -> ExitCode {
    let args = cli::Cli::parse_args();
    // What an FMU's library prints goes to standard error, not into this output.
    truckride::console::guard_stdout();
    let code = run(args);
    truckride::console::finish();
    if truckride::fmi::any_given_up() {
        // An FMU call that never returned still runs on its thread and may hold what the
        // exit handlers wait for (Python's lock): end without them.
        let _ = std::io::stderr().flush();
        // SAFETY: ends the process at once; its output is written and flushed.
        unsafe { libc::_exit(i32::from(code)) };
    }
    ExitCode::from(code)
}

/// Runs the command: its exit code.
fn run(args: cli::Cli) -> u8 {
    // A failure to install the handler only loses the clean-up on a signal.
    if !args.handles_signals() {
        let _ = truckride::output::install_signal_cleanup();
    }
    match cli::run(args) {
        Ok(()) => 0,
        Err(e) => {
            truckride::output::remove_live_temporaries();
            let pipe = |k: std::io::ErrorKind| k == std::io::ErrorKind::BrokenPipe;
            let broken_pipe = e
                .downcast_ref::<cli::StdoutError>()
                .is_some_and(|s| pipe(s.0.kind()))
                || e.chain().any(|c| {
                    matches!(
                        c.downcast_ref::<truckride::output::OutputError>(),
                        Some(truckride::output::OutputError::Stdout(io)) if pipe(io.kind())
                    )
                });
            if broken_pipe {
                let _ =
                    signal_hook::low_level::emulate_default_handler(signal_hook::consts::SIGPIPE);
                return 141;
            }
            let _ = writeln!(std::io::stderr(), "error: {}", cli::message(&e));
            2
        }
    }
}
