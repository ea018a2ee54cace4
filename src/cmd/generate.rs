//! `cuegen generate`: the generated Rust of a chain.

use crate::cli::GenerateArgs;
use crate::cli_error::CliError;
use crate::output::write_file;

/// Prints or writes the generated source.
pub fn run(args: &GenerateArgs) -> Result<String, CliError> {
    let chain = args.chain.resolve_chain()?;
    let source = kinematics_gen::generate_source(chain.definition(), args.variant)?;
    match &args.output {
        Some(path) => {
            write_file(path, &source)?;
            eprintln!(
                "wrote {} ({} lines)",
                path.display(),
                source.lines().count()
            );
            Ok(String::new())
        }
        None => Ok(source),
    }
}
