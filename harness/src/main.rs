use clap::Parser;

fn main() {
    let cli = limbic_harness::cli::Cli::parse();
    if let Err(e) = limbic_harness::cli::run(cli) {
        eprintln!("limbic: error: {e}");
        std::process::exit(1);
    }
}
