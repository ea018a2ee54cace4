//! The build-script API: generate chain modules into `OUT_DIR`.

use std::path::{Path, PathBuf};

use quote::quote;

use crate::chain::ChainDef;
use crate::config::load_config;
use crate::error::Error;
use crate::generate::{module_ident, module_tokens};
use crate::preset::Preset;
use crate::variant::Variant;

/// Generates Rust modules for chains, for use from a `build.rs`.
///
/// The written file holds one module per chain (named after the chain,
/// `sapphire-space` → `sapphire_space`) with one submodule per variant
/// (`exact`, `paper`, `small_angle`), each with `DOF`, `DOF_NAMES`, the
/// limits, `eval`, `eval_with_jacobian`, the `JAC_*` sparsity pattern and
/// `pub static CHAIN`, a `cuegen_runtime::Chain` (with `MRP_CHAIN` as its
/// MRP sibling); at the top level, `CHAINS` lists every chain as
/// `(chain name, variant name, &CHAIN)`. The generated code uses
/// `::cuegen_runtime`, so the crate that includes it depends on
/// `cuegen-runtime` (as a prost user depends on `prost`).
///
/// ```no_run
/// // build.rs
/// fn main() -> Result<(), kinematics_gen::Error> {
///     kinematics_gen::Builder::new()
///         .config("configs/my-simulator.toml")
///         .variants(&[kinematics_gen::Variant::Exact])
///         .compile("chains.rs")?;
///     Ok(())
/// }
/// ```
/// and in the crate:
/// ```ignore
/// include!(concat!(env!("OUT_DIR"), "/chains.rs"));
/// let y = my_simulator::exact::eval(&q, &qd, &qdd);
/// let mpc = mpc::Mpc::new(&my_simulator::exact::CHAIN, mpc::Settings::default());
/// ```
/// (`examples/custom-chain` in the cuegen repository is such a crate.)
#[derive(Clone, Debug, Default)]
pub struct Builder {
    chains: Vec<ChainDef>,
    configs: Vec<PathBuf>,
    variants: Option<Vec<Variant>>,
    out_dir: Option<PathBuf>,
}

impl Builder {
    /// A builder with no chains, all variants, and `OUT_DIR` as output.
    pub fn new() -> Self {
        Self::default()
    }

    /// Adds a built-in preset.
    pub fn preset(&mut self, preset: Preset) -> &mut Self {
        self.chains.push(preset.chain());
        self
    }

    /// Adds the chain of a configuration file (read when compiling; cargo
    /// is told to rerun the build script when it changes).
    pub fn config(&mut self, path: impl AsRef<Path>) -> &mut Self {
        self.configs.push(path.as_ref().to_owned());
        self
    }

    /// Adds a chain built in code.
    pub fn chain(&mut self, chain: ChainDef) -> &mut Self {
        self.chains.push(chain);
        self
    }

    /// Generates only these variants (default: all).
    pub fn variants(&mut self, variants: &[Variant]) -> &mut Self {
        self.variants = Some(variants.to_vec());
        self
    }

    /// Writes into `dir` instead of `OUT_DIR`.
    pub fn out_dir(&mut self, dir: impl AsRef<Path>) -> &mut Self {
        self.out_dir = Some(dir.as_ref().to_owned());
        self
    }

    /// The generated source of all chains, formatted.
    pub fn source(&self) -> Result<String, Error> {
        let mut chains = self.chains.clone();
        for path in &self.configs {
            chains.push(load_config(path)?);
        }
        let variants = self
            .variants
            .clone()
            .unwrap_or_else(|| Variant::ALL.to_vec());
        let mut modules = Vec::new();
        let mut table = Vec::new();
        for chain in &chains {
            let name = module_ident(chain.name());
            let doc = format!(" Generated kinematics of the `{}` chain.", chain.name());
            let mut subs = Vec::new();
            for &v in &variants {
                let body = module_tokens(chain, v)?;
                let sub = quote::format_ident!("{}", v.module_name());
                let sub_doc = format!(" The `{}` variant of `{}`.", v.name(), chain.name());
                subs.push(quote! {
                    #[doc = #sub_doc]
                    pub mod #sub { #body }
                });
                let (chain_name, variant_name) = (chain.name(), v.name());
                table.push(quote!((#chain_name, #variant_name, &#name::#sub::CHAIN)));
            }
            modules.push(quote! {
                #[doc = #doc]
                #[allow(clippy::all, clippy::pedantic, unused)]
                pub mod #name { #(#subs)* }
            });
        }
        let n = proc_macro2::Literal::usize_unsuffixed(table.len());
        Ok(codegen::format_file(quote! {
            #(#modules)*
            /// Every chain of this file: `(chain name, variant name, chain)`.
            pub static CHAINS: [(&str, &str, &(dyn ::cuegen_runtime::Chain + Sync)); #n] = [#(#table),*];
        })?)
    }

    /// Writes the generated source to `file_name` in the output directory
    /// (only when its contents changed) and returns the path written.
    pub fn compile(&self, file_name: &str) -> Result<PathBuf, Error> {
        for path in &self.configs {
            println!("cargo:rerun-if-changed={}", path.display());
        }
        let dir = match &self.out_dir {
            Some(d) => d.clone(),
            None => std::env::var_os("OUT_DIR")
                .map(PathBuf::from)
                .ok_or(Error::NoOutDir)?,
        };
        let path = dir.join(file_name);
        let source = self.source()?;
        let io = |source| Error::Io {
            path: path.clone(),
            source,
        };
        if std::fs::read_to_string(&path).ok().as_deref() != Some(source.as_str()) {
            std::fs::create_dir_all(&dir).map_err(io)?;
            std::fs::write(&path, source).map_err(io)?;
        }
        Ok(path)
    }
}

/// Generates every preset in every variant into `OUT_DIR/file_name`: the
/// one-call shortcut of [`Builder`].
pub fn compile_presets(file_name: &str) -> Result<PathBuf, Error> {
    let mut b = Builder::new();
    for &p in Preset::ALL {
        b.preset(p);
    }
    b.compile(file_name)
}
