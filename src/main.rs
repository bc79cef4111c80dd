//! `truckride`: the command-line shell over the library. Parses arguments, calls the
//! library, prints; every error exits with code 2 and a message that names the problem,
//! after removing any temporary output file. Standard output closed early (`| head`)
//! ends the program quietly, by SIGPIPE, as Unix tools end.

mod cli;

use std::io::Write;
use std::process::ExitCode;

fn main() -> ExitCode {
    let args = cli::Cli::parse_args();
    // A failure to install the handler only loses the clean-up on a signal.
    if !args.handles_signals() {
        let _ = truckride::output::install_signal_cleanup();
    }
    match cli::run(args) {
        Ok(()) => ExitCode::SUCCESS,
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
                return ExitCode::from(141);
            }
            let _ = writeln!(std::io::stderr(), "error: {}", cli::message(&e));
            ExitCode::from(2)
        }
    }
}
