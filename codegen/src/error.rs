//! Errors of function definition and code generation.

/// A function definition that cannot be compiled, with the names involved.
#[derive(Clone, Debug, PartialEq, Eq, thiserror::Error)]
#[non_exhaustive]
pub enum Error {
    /// A function, input or output name that is not a Rust identifier.
    #[error("function `{function}`: `{name}` is not a valid Rust identifier")]
    InvalidName {
        /// The function.
        function: String,
        /// The offending name.
        name: String,
    },
    /// Two inputs or outputs of one function share a name.
    #[error("function `{function}`: the name `{name}` is used twice")]
    DuplicateName {
        /// The function.
        function: String,
        /// The repeated name.
        name: String,
    },
    /// An input element that is not a variable.
    #[error("function `{function}`, input `{input}[{index}]`: `{expr}` is not a variable")]
    NotAVariable {
        /// The function.
        function: String,
        /// The input array.
        input: String,
        /// Position in the input array.
        index: usize,
        /// The expression given.
        expr: String,
    },
    /// A variable bound to two input positions.
    #[error(
        "function `{function}`, input `{input}[{index}]`: variable `{var}` is already an input"
    )]
    VariableBoundTwice {
        /// The function.
        function: String,
        /// The input array of the second binding.
        input: String,
        /// Position of the second binding.
        index: usize,
        /// The variable.
        var: String,
    },
    /// An output that depends on a variable that is no input.
    #[error("function `{function}`, output `{output}[{index}]`: depends on `{var}`, which is not an input")]
    UnboundVariable {
        /// The function.
        function: String,
        /// The output array.
        output: String,
        /// Position in the output array.
        index: usize,
        /// The unbound variable.
        var: String,
    },
    /// Emitted tokens that do not parse as Rust (a bug in the emitter or in
    /// tokens handed to `format_file`; feature `emit`).
    #[error("generated code does not parse: {0}")]
    Syntax(String),
}

/// Input or output slices of the wrong length given to [`crate::Tape::eval`].
#[derive(Clone, Copy, Debug, PartialEq, Eq, thiserror::Error)]
#[error(
    "tape expects {expected_input} inputs and {expected_output} outputs, got {input} and {output}"
)]
pub struct LengthMismatch {
    /// Inputs the tape reads.
    pub expected_input: usize,
    /// Outputs the tape writes.
    pub expected_output: usize,
    /// Inputs given.
    pub input: usize,
    /// Outputs given.
    pub output: usize,
}
