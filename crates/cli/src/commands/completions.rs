//! `exodyn completions SHELL`: the shell's completion script for every subcommand and option,
//! on stdout (clap_complete), e.g. `exodyn completions bash > ~/.local/share/bash-completion/completions/exodyn`.

/// Arguments of `exodyn completions`.
#[derive(clap::Args)]
pub struct Args {
    /// The shell: bash, zsh, fish, elvish or powershell.
    #[arg(value_enum)]
    pub shell: clap_complete::Shell,
}

/// Runs `exodyn completions`.
pub fn run(args: Args) -> anyhow::Result<()> {
    let mut cmd = crate::cli();
    clap_complete::generate(args.shell, &mut cmd, "exodyn", &mut std::io::stdout());
    Ok(())
}
