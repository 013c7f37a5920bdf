//! Numeric fields: a number, or an expression over the file's parameters, compiled once.
//!
//! Grammar (docs/SYSTEM.md "Parameters and expressions"):
//!
//! ```text
//! expr  := term (('+' | '-') term)*
//! term  := unary (('*' | '/') unary)*
//! unary := ('+' | '-') unary | atom
//! atom  := number | name | func '(' expr ')' | '(' expr ')'
//! func  := sqrt | sin | cos | tan | deg          (radians; deg: degrees to radians)
//! ```
//!
//! Why a small parser of our own instead of an expression crate: the grammar is five
//! operators and five functions, and we need three things the general-purpose crates we
//! looked at do not give together: names resolved once to parameter indices (a study
//! re-evaluates thousands of designs without touching a string), errors that point at the
//! character of the expression where they arise, and a closed set of functions (an
//! expression crate would accept `exp` or `max`, which the file format does not define).
//! The compiled form is a postfix program evaluated on a small stack.

use std::fmt;

/// The functions an expression may call.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Function {
    /// `sqrt(x)`.
    Sqrt,
    /// `sin(x)`, `x` in radians.
    Sin,
    /// `cos(x)`, `x` in radians.
    Cos,
    /// `tan(x)`, `x` in radians.
    Tan,
    /// `deg(x)`: `x` degrees in radians, `x·π/180`.
    Deg,
}

impl Function {
    const ALL: [(&'static str, Function); 5] = [
        ("sqrt", Function::Sqrt),
        ("sin", Function::Sin),
        ("cos", Function::Cos),
        ("tan", Function::Tan),
        ("deg", Function::Deg),
    ];

    fn apply(self, x: f64) -> f64 {
        match self {
            Function::Sqrt => x.sqrt(),
            Function::Sin => x.sin(),
            Function::Cos => x.cos(),
            Function::Tan => x.tan(),
            Function::Deg => x.to_radians(),
        }
    }
}

/// One instruction of the postfix program.
#[derive(Debug, Clone, Copy, PartialEq)]
enum Op {
    Const(f64),
    Param(usize),
    Add,
    Sub,
    Mul,
    Div,
    Neg,
    Call(Function),
}

/// A compiled numeric field: a constant, one parameter, or a postfix program.
#[derive(Debug, Clone, PartialEq)]
pub struct Expr {
    ops: Vec<Op>,
    /// The most values the program holds on its stack at once.
    height: usize,
    /// The source text (empty for a plain number given as a number).
    text: String,
}

/// Why an expression does not compile.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct ExprError {
    /// Character offset in the expression where the problem is.
    pub offset: usize,
    /// What is wrong, in words.
    pub message: String,
}

impl fmt::Display for ExprError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{} (at character {})", self.message, self.offset + 1)
    }
}

/// Deepest nesting accepted; deeper expressions are an error, not a stack overflow.
const MAX_DEPTH: usize = 64;

impl Expr {
    /// A constant.
    pub fn constant(value: f64) -> Expr {
        Expr {
            ops: vec![Op::Const(value)],
            height: 1,
            text: String::new(),
        }
    }

    /// Compiles `text`, resolving names with `lookup` (name → parameter index). `suggest`
    /// gives what the error says after an unknown name (such as ``"; did you mean `x`?"``,
    /// or the valid names; empty for nothing).
    ///
    /// # Errors
    /// An [`ExprError`] naming the offending character: a syntax error, an unknown name
    /// (with the closest valid one), an unknown function, or nesting deeper than 64.
    pub fn compile(
        text: &str,
        lookup: &dyn Fn(&str) -> Option<usize>,
        suggest: &dyn Fn(&str) -> String,
    ) -> Result<Expr, ExprError> {
        let chars: Vec<char> = text.chars().collect();
        let mut p = Parser {
            chars: &chars,
            pos: 0,
            ops: Vec::new(),
            lookup,
            suggest,
            depth: 0,
        };
        p.skip_ws();
        if p.pos == chars.len() {
            return Err(ExprError {
                offset: 0,
                message: "the expression is empty".into(),
            });
        }
        p.expr()?;
        p.skip_ws();
        if p.pos < chars.len() {
            return Err(p.error(format!("unexpected `{}`", chars[p.pos])));
        }
        let mut ops = p.ops;
        fold_constants(&mut ops);
        Ok(Expr {
            height: stack_height(&ops),
            ops,
            text: text.to_string(),
        })
    }

    /// The source text ("" for a number given as a number).
    pub fn text(&self) -> &str {
        &self.text
    }

    /// The constant value, if the field does not depend on any parameter.
    pub fn as_constant(&self) -> Option<f64> {
        match self.ops.as_slice() {
            [Op::Const(v)] => Some(*v),
            _ => None,
        }
    }

    /// The indices of the parameters the field reads, ascending, without repeats.
    pub fn parameters(&self) -> Vec<usize> {
        let mut out: Vec<usize> = self
            .ops
            .iter()
            .filter_map(|op| match op {
                Op::Param(i) => Some(*i),
                _ => None,
            })
            .collect();
        out.sort_unstable();
        out.dedup();
        out
    }

    /// Evaluates the field with parameter values `values` (indexed as compiled).
    ///
    /// # Panics
    /// If a compiled index is out of range of `values` (a programming error: the values
    /// must come from the same parameter table).
    pub fn eval(&self, values: &[f64]) -> f64 {
        // The common cases without a stack.
        match self.ops.as_slice() {
            [Op::Const(v)] => return *v,
            [Op::Param(i)] => return values[*i],
            _ => {}
        }
        // a small stack for the usual short fields (no 66-entry stack to clear per call)
        if self.height <= SMALL_STACK {
            run::<SMALL_STACK>(&self.ops, values)
        } else {
            run::<{ MAX_DEPTH + 2 }>(&self.ops, values)
        }
    }
}

/// Stack size for fields whose program needs no more.
const SMALL_STACK: usize = 8;

/// The most values `ops` holds on the stack at once.
fn stack_height(ops: &[Op]) -> usize {
    let (mut top, mut most) = (0usize, 0usize);
    for op in ops {
        match op {
            Op::Const(_) | Op::Param(_) => top += 1,
            Op::Neg | Op::Call(_) => {}
            Op::Add | Op::Sub | Op::Mul | Op::Div => top -= 1,
        }
        most = most.max(top);
    }
    most
}

/// Runs the postfix program `ops` on a stack of `N` entries (at least its height).
#[inline(always)]
fn run<const N: usize>(ops: &[Op], values: &[f64]) -> f64 {
    let mut stack = [0.0f64; N];
    let mut top = 0usize;
    for op in ops {
        match *op {
            Op::Const(v) => {
                stack[top] = v;
                top += 1;
            }
            Op::Param(i) => {
                stack[top] = values[i];
                top += 1;
            }
            Op::Neg => stack[top - 1] = -stack[top - 1],
            Op::Call(f) => stack[top - 1] = f.apply(stack[top - 1]),
            Op::Add | Op::Sub | Op::Mul | Op::Div => {
                let b = stack[top - 1];
                let a = stack[top - 2];
                top -= 1;
                stack[top - 1] = match *op {
                    Op::Add => a + b,
                    Op::Sub => a - b,
                    Op::Mul => a * b,
                    _ => a / b,
                };
            }
        }
    }
    stack[0]
}

/// Replaces every operation on constants by its value, so that a field such as `"0.5 * 2"`
/// costs one load.
fn fold_constants(ops: &mut Vec<Op>) {
    let mut out: Vec<Op> = Vec::with_capacity(ops.len());
    for &op in ops.iter() {
        let n = out.len();
        let folded = match op {
            Op::Neg | Op::Call(_) => match out.last() {
                Some(Op::Const(a)) => Some((
                    1,
                    if let Op::Call(f) = op {
                        f.apply(*a)
                    } else {
                        -a
                    },
                )),
                _ => None,
            },
            Op::Add | Op::Sub | Op::Mul | Op::Div if n >= 2 => match (out[n - 2], out[n - 1]) {
                (Op::Const(a), Op::Const(b)) => Some((
                    2,
                    match op {
                        Op::Add => a + b,
                        Op::Sub => a - b,
                        Op::Mul => a * b,
                        _ => a / b,
                    },
                )),
                _ => None,
            },
            _ => None,
        };
        match folded {
            Some((pop, v)) => {
                out.truncate(n - pop);
                out.push(Op::Const(v));
            }
            None => out.push(op),
        }
    }
    *ops = out;
}

struct Parser<'a> {
    chars: &'a [char],
    pos: usize,
    ops: Vec<Op>,
    lookup: &'a dyn Fn(&str) -> Option<usize>,
    suggest: &'a dyn Fn(&str) -> String,
    depth: usize,
}

impl Parser<'_> {
    fn error(&self, message: String) -> ExprError {
        ExprError {
            offset: self.pos,
            message,
        }
    }

    fn skip_ws(&mut self) {
        while self.pos < self.chars.len() && self.chars[self.pos].is_whitespace() {
            self.pos += 1;
        }
    }

    fn peek(&mut self) -> Option<char> {
        self.skip_ws();
        self.chars.get(self.pos).copied()
    }

    fn expr(&mut self) -> Result<(), ExprError> {
        self.depth += 1;
        if self.depth > MAX_DEPTH {
            return Err(self.error(format!(
                "the expression is nested more than {MAX_DEPTH} levels deep"
            )));
        }
        self.term()?;
        while let Some(c @ ('+' | '-')) = self.peek() {
            self.pos += 1;
            self.term()?;
            self.ops.push(if c == '+' { Op::Add } else { Op::Sub });
        }
        self.depth -= 1;
        Ok(())
    }

    fn term(&mut self) -> Result<(), ExprError> {
        self.unary()?;
        while let Some(c @ ('*' | '/')) = self.peek() {
            self.pos += 1;
            self.unary()?;
            self.ops.push(if c == '*' { Op::Mul } else { Op::Div });
        }
        Ok(())
    }

    fn unary(&mut self) -> Result<(), ExprError> {
        match self.peek() {
            Some('-') => {
                self.pos += 1;
                self.depth += 1;
                if self.depth > MAX_DEPTH {
                    return Err(self.error(format!(
                        "the expression is nested more than {MAX_DEPTH} levels deep"
                    )));
                }
                self.unary()?;
                self.depth -= 1;
                self.ops.push(Op::Neg);
                Ok(())
            }
            Some('+') => {
                self.pos += 1;
                self.unary()
            }
            _ => self.atom(),
        }
    }

    fn atom(&mut self) -> Result<(), ExprError> {
        match self.peek() {
            None => Err(self.error("the expression ends where a value is expected".into())),
            Some('(') => {
                self.pos += 1;
                self.expr()?;
                self.close()
            }
            Some(c) if c.is_ascii_digit() || c == '.' => self.number(),
            Some(c) if c.is_ascii_alphabetic() || c == '_' => self.name(),
            Some(c) => Err(self.error(format!("unexpected `{c}` where a value is expected"))),
        }
    }

    fn close(&mut self) -> Result<(), ExprError> {
        if self.peek() == Some(')') {
            self.pos += 1;
            Ok(())
        } else {
            Err(self.error("a `(` is not closed: `)` expected".into()))
        }
    }

    fn number(&mut self) -> Result<(), ExprError> {
        let start = self.pos;
        let c = self.chars;
        let mut i = self.pos;
        while i < c.len() && (c[i].is_ascii_digit() || c[i] == '.') {
            i += 1;
        }
        if i < c.len() && (c[i] == 'e' || c[i] == 'E') {
            let mut j = i + 1;
            if j < c.len() && (c[j] == '+' || c[j] == '-') {
                j += 1;
            }
            if j < c.len() && c[j].is_ascii_digit() {
                while j < c.len() && c[j].is_ascii_digit() {
                    j += 1;
                }
                i = j;
            }
        }
        let text: String = c[start..i].iter().collect();
        match text.parse::<f64>() {
            Ok(v) => {
                self.pos = i;
                self.ops.push(Op::Const(v));
                Ok(())
            }
            Err(_) => Err(self.error(format!("`{text}` is not a number"))),
        }
    }

    fn name(&mut self) -> Result<(), ExprError> {
        let start = self.pos;
        let c = self.chars;
        let mut i = self.pos;
        while i < c.len() && (c[i].is_ascii_alphanumeric() || c[i] == '_') {
            i += 1;
        }
        let name: String = c[start..i].iter().collect();
        self.pos = i;
        if self.peek() == Some('(') {
            let Some(&(_, f)) = Function::ALL.iter().find(|(n, _)| *n == name) else {
                self.pos = start;
                return Err(self.error(format!(
                    "unknown function `{name}`; the functions are sqrt, sin, cos, tan and deg"
                )));
            };
            self.pos += 1;
            self.expr()?;
            self.close()?;
            self.ops.push(Op::Call(f));
            return Ok(());
        }
        match (self.lookup)(&name) {
            Some(index) => {
                self.ops.push(Op::Param(index));
                Ok(())
            }
            None => {
                self.pos = start;
                let hint = (self.suggest)(&name);
                Err(self.error(format!("unknown parameter `{name}`{hint}")))
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn compile(text: &str) -> Result<Expr, ExprError> {
        let names = ["l5", "l11", "b_tandem", "k"];
        Expr::compile(text, &|n| names.iter().position(|x| *x == n), &|n| {
            names
                .iter()
                .find(|x| strsim::levenshtein(x, n) <= 2)
                .map_or(String::new(), |s| format!("; did you mean `{s}`?"))
        })
    }

    #[test]
    fn arithmetic_follows_the_usual_precedence() {
        let v = [2.0, 3.0, 0.5, 10.0];
        assert_eq!(compile("l5 + l11").unwrap().eval(&v), 5.0);
        assert_eq!(compile("l5 + l11 * k").unwrap().eval(&v), 32.0);
        assert_eq!(compile("(l5 + l11) * k").unwrap().eval(&v), 50.0);
        assert_eq!(compile("-l5 - -l11").unwrap().eval(&v), 1.0);
        assert_eq!(compile("k / l5 / l11").unwrap().eval(&v), 10.0 / 2.0 / 3.0);
        assert_eq!(compile("1.5e3 * b_tandem").unwrap().eval(&v), 750.0);
        assert_eq!(compile("sqrt(k * 10)").unwrap().eval(&v), 10.0);
        assert_eq!(compile("deg(180)").unwrap().eval(&v), std::f64::consts::PI);
        assert_eq!(
            compile("cos(deg(60))").unwrap().eval(&v),
            60f64.to_radians().cos()
        );
        assert_eq!(compile(" sin( 0 ) + tan(0) ").unwrap().eval(&v), 0.0);
    }

    #[test]
    fn constants_fold_and_parameters_are_listed() {
        let e = compile("0.5 * 2 + deg(90) * 0").unwrap();
        assert_eq!(e.as_constant(), Some(1.0));
        let e = compile("-l2x").unwrap_err();
        assert!(e.message.contains("unknown parameter `l2x`"), "{e}");
        let e = compile("l11 * k + l11 - l5").unwrap();
        assert_eq!(e.parameters(), vec![0, 1, 3]);
        assert_eq!(e.as_constant(), None);
        assert_eq!(e.text(), "l11 * k + l11 - l5");
    }

    #[test]
    fn errors_point_at_the_character() {
        let e = compile("l5 + l111").unwrap_err();
        assert_eq!(e.offset, 5);
        assert!(e.message.contains("did you mean `l11`"), "{e}");
        let e = compile("l5 +").unwrap_err();
        assert!(e.message.contains("ends where a value"), "{e}");
        let e = compile("(l5 + 1").unwrap_err();
        assert!(e.message.contains("not closed"), "{e}");
        let e = compile("exp(1)").unwrap_err();
        assert!(e.message.contains("unknown function `exp`"), "{e}");
        assert_eq!(e.offset, 0);
        let e = compile("l5 l11").unwrap_err();
        assert!(e.message.contains("unexpected `l`"), "{e}");
        let e = compile("   ").unwrap_err();
        assert!(e.message.contains("empty"), "{e}");
        let e = compile("1..2").unwrap_err();
        assert!(e.message.contains("not a number"), "{e}");
        let deep = format!("{}1{}", "(".repeat(100), ")".repeat(100));
        assert!(compile(&deep).unwrap_err().message.contains("nested"));
        let deep = format!("{}1", "-".repeat(100));
        assert!(compile(&deep).unwrap_err().message.contains("nested"));
    }
}
