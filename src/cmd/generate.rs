//! `cuegen generate`: the generated Rust of a chain.

use crate::chain_arg::chain_definition;
use crate::cli::GenerateArgs;
use crate::error::{write_file, CliError};

/// Prints or writes the generated source.
pub fn run(args: &GenerateArgs) -> Result<String, CliError> {
    let chain = chain_definition(&args.chain)?;
    let source = kinematics_gen::generate_source(&chain, args.variant)?;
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
