//! Functions: named array inputs (variables) and outputs (expressions) of a
//! graph, the unit that is emitted as Rust or compiled to a tape.

use std::collections::{HashMap, HashSet};

#[cfg(feature = "emit")]
use proc_macro2::TokenStream;

use crate::error::Error;
use crate::graph::{Expr, Graph, VarId};
use crate::schedule::{Program, Slot};

/// A function of a graph with named array inputs and outputs.
///
/// Emitted as `fn name(in_0: &[f64; N0], …, out_0: &mut [f64; M0], …)`
/// with inputs first, outputs after, each in the order they were added.
///
/// # Example
/// ```
/// use codegen::{Function, Graph};
/// let g = Graph::new();
/// let x = g.vars("x", 2);
/// let f = Function::new(&g, "norm")
///     .input("x", &x)
///     .output("r", &[(x[0] * x[0] + x[1] * x[1]).sqrt()]);
/// let src = f.to_rust().unwrap();
/// assert!(src.contains("pub fn norm(x: &[f64; 2], r: &mut [f64; 1])"));
/// let mut tape = f.to_tape().unwrap();
/// let mut r = [0.0];
/// tape.eval(&[3.0, 4.0], &mut r).unwrap();
/// assert_eq!(r, [5.0]);
/// ```
pub struct Function<'g> {
    graph: &'g Graph,
    name: String,
    doc: Option<String>,
    inputs: Vec<(String, Vec<Expr<'g>>)>,
    outputs: Vec<(String, Vec<Expr<'g>>)>,
}

impl<'g> Function<'g> {
    /// A function named `name` of `graph`, with no inputs or outputs yet.
    pub fn new(graph: &'g Graph, name: &str) -> Self {
        Self {
            graph,
            name: name.to_owned(),
            doc: None,
            inputs: Vec::new(),
            outputs: Vec::new(),
        }
    }

    /// Sets the doc comment of the emitted function.
    pub fn doc(mut self, text: &str) -> Self {
        self.doc = Some(text.to_owned());
        self
    }

    /// Adds an input array whose elements are the variables `vars`.
    pub fn input(mut self, name: &str, vars: &[Expr<'g>]) -> Self {
        self.inputs.push((name.to_owned(), vars.to_vec()));
        self
    }

    /// Adds an output array with elements `values`.
    pub fn output(mut self, name: &str, values: &[Expr<'g>]) -> Self {
        self.outputs.push((name.to_owned(), values.to_vec()));
        self
    }

    /// The function's name.
    pub fn name(&self) -> &str {
        &self.name
    }

    /// The doc comment, if set.
    #[cfg(feature = "emit")]
    pub(crate) fn doc_text(&self) -> Option<&str> {
        self.doc.as_deref()
    }

    /// Input names and lengths, in order.
    pub fn inputs(&self) -> impl Iterator<Item = (&str, usize)> {
        self.inputs.iter().map(|(n, v)| (n.as_str(), v.len()))
    }

    /// Output names and lengths, in order.
    pub fn outputs(&self) -> impl Iterator<Item = (&str, usize)> {
        self.outputs.iter().map(|(n, v)| (n.as_str(), v.len()))
    }

    /// Weighted operation count of one evaluation (see [`Graph::cost`]).
    pub fn cost(&self) -> usize {
        let roots: Vec<Expr<'g>> = self.outputs.iter().flat_map(|(_, v)| v.clone()).collect();
        self.graph.cost(&roots)
    }

    /// The Rust item (a `pub fn`) as tokens (feature `emit`).
    #[cfg(feature = "emit")]
    pub fn to_tokens(&self) -> Result<TokenStream, Error> {
        Ok(crate::emit::function_tokens(self, &self.program()?))
    }

    /// The function as formatted Rust source (a file holding just this
    /// function; feature `emit`).
    #[cfg(feature = "emit")]
    pub fn to_rust(&self) -> Result<String, Error> {
        crate::emit::format_file(self.to_tokens()?)
    }

    /// The function compiled to a tape for evaluation at run time.
    pub fn to_tape(&self) -> Result<crate::Tape, Error> {
        Ok(crate::Tape::new(&self.program()?))
    }

    /// Validates the definition and lowers it to a program.
    fn program(&self) -> Result<Program, Error> {
        let err_name = |name: &str| Error::InvalidName {
            function: self.name.clone(),
            name: name.to_owned(),
        };
        if !is_identifier(&self.name) {
            return Err(err_name(&self.name));
        }
        let mut names = HashSet::new();
        for name in self.inputs.iter().chain(&self.outputs).map(|(n, _)| n) {
            if !is_identifier(name) {
                return Err(err_name(name));
            }
            // `r#x` and `x` are the same identifier.
            if !names.insert(unraw(name)) {
                return Err(Error::DuplicateName {
                    function: self.name.clone(),
                    name: name.clone(),
                });
            }
        }
        let mut bindings: HashMap<VarId, Slot> = HashMap::new();
        for (array, (input, vars)) in self.inputs.iter().enumerate() {
            for (index, v) in vars.iter().enumerate() {
                let Some(var) = v.as_var() else {
                    return Err(Error::NotAVariable {
                        function: self.name.clone(),
                        input: input.clone(),
                        index,
                        expr: v.to_string(),
                    });
                };
                if bindings.insert(var, Slot::Input { array, index }).is_some() {
                    return Err(Error::VariableBoundTwice {
                        function: self.name.clone(),
                        input: input.clone(),
                        index,
                        var: v.to_string(),
                    });
                }
            }
        }
        let roots: Vec<Vec<_>> = self
            .outputs
            .iter()
            .map(|(_, v)| v.iter().map(|e| e.id()).collect())
            .collect();
        let input_lens: Vec<usize> = self.inputs.iter().map(|(_, v)| v.len()).collect();
        Program::lower(&self.graph.arena(), &bindings, &input_lens, &roots).map_err(
            |(output, index, var)| Error::UnboundVariable {
                function: self.name.clone(),
                output: self.outputs[output].0.clone(),
                index,
                var: self.graph.arena().var_name(var).to_owned(),
            },
        )
    }

    /// Input names, for the emitter.
    #[cfg(feature = "emit")]
    pub(crate) fn input_names(&self) -> impl Iterator<Item = &str> {
        self.inputs.iter().map(|(n, _)| n.as_str())
    }
}

/// Whether `s` is a plain (non-keyword) Rust identifier or a raw one
/// (`r#in`), exactly: what `syn::parse_str::<syn::Ident>(s)` accepts as all
/// of `s` (the tokenizer would take `" x"` or `"x // c"` as `x`), written
/// out so that tapes need no syn.
fn is_identifier(s: &str) -> bool {
    match s.strip_prefix("r#") {
        // These cannot be raw identifiers.
        Some(raw) => {
            is_ident_chars(raw) && !matches!(raw, "_" | "super" | "self" | "Self" | "crate")
        }
        None => is_ident_chars(s) && !KEYWORDS.contains(&s),
    }
}

/// A start character (`_` or XID_Start) followed by XID_Continue ones.
fn is_ident_chars(s: &str) -> bool {
    let mut chars = s.chars();
    chars
        .next()
        .is_some_and(|c| c == '_' || unicode_ident::is_xid_start(c))
        && chars.all(unicode_ident::is_xid_continue)
}

/// The words syn refuses as identifiers (its `accept_as_ident`: the
/// strict and reserved keywords of the Rust reference, and `_`).
const KEYWORDS: &[&str] = &[
    "_", "abstract", "as", "async", "await", "become", "box", "break", "const", "continue",
    "crate", "do", "dyn", "else", "enum", "extern", "false", "final", "fn", "for", "if", "impl",
    "in", "let", "loop", "macro", "match", "mod", "move", "mut", "override", "priv", "pub", "ref",
    "return", "Self", "self", "static", "struct", "super", "trait", "true", "try", "type",
    "typeof", "unsafe", "unsized", "use", "virtual", "where", "while", "yield",
];

/// An identifier without its raw prefix `r#`.
pub(crate) fn unraw(name: &str) -> &str {
    name.strip_prefix("r#").unwrap_or(name)
}

#[cfg(all(test, feature = "emit"))]
mod tests {
    use super::is_identifier;

    /// The hand-written check accepts exactly what syn's `Ident` parser
    /// accepts as the whole string (keywords, raw identifiers, Unicode,
    /// whitespace and comments around a name).
    #[test]
    fn identifiers_as_syn_parses_them() {
        let names = [
            "x",
            "_x",
            "__",
            "x1",
            "q_dot",
            "ψ",
            "φ_d",
            "é",
            "Self",
            "self",
            "_",
            "fn",
            "in",
            "r#in",
            "r#fn",
            "r#x",
            "r#_",
            "r#crate",
            "r#self",
            "r#Self",
            "r#super",
            "r#",
            "1f",
            "a-b",
            " y",
            "y ",
            "y // note",
            "/* c */y",
            "",
            "true",
            "union",
            "gen",
            "dyn",
            "async",
            "try",
            "r#try",
            "x.y",
            "r#r#x",
            "b",
            "br",
            "r",
            "c",
        ];
        for name in names {
            let syn = syn::parse_str::<syn::Ident>(name).is_ok_and(|id| id == name);
            assert_eq!(is_identifier(name), syn, "{name:?}");
        }
    }
}
