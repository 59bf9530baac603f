use clap::Parser;

fn main() {
    restore_default_sigpipe();
    let cli = limbic_harness::cli::Cli::parse();
    if let Err(e) = limbic_harness::cli::run(cli) {
        eprintln!("limbic: error: {e}");
        std::process::exit(1);
    }
}

/// Rust's runtime ignores SIGPIPE, so a closed pipe (`limbic experiment --summarise … | head`)
/// makes the next `println!` panic with a backtrace. A command-line tool should end quietly
/// there, as `cat` does: the default action ends the process.
fn restore_default_sigpipe() {
    #[cfg(unix)]
    {
        const SIGPIPE: i32 = 13;
        const SIG_DFL: usize = 0;
        extern "C" {
            fn signal(signum: i32, handler: usize) -> usize;
        }
        // SAFETY: setting a signal's disposition to its default, before any other thread
        // exists; `signal` is the C library's, with the C ABI declared above.
        unsafe {
            signal(SIGPIPE, SIG_DFL);
        }
    }
}
