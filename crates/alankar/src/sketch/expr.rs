//! Dimension values: a number or an arithmetic expression over named parameters
//! (`"size_mm / 2"`, `"0.45 * size_mm"`, `"(size_mm - gap) / 3"`), with `sqrt` and
//! `sin`, `cos`, `tan` of an angle in degrees.

use std::collections::BTreeMap;

/// Evaluates `text` with `params`; the error says what is wrong and where.
pub fn eval(text: &str, params: &BTreeMap<String, f64>) -> Result<f64, String> {
    let tokens = tokenize(text)?;
    let mut p = Parser {
        tokens: &tokens,
        at: 0,
        params,
    };
    let v = p.sum()?;
    if p.at != tokens.len() {
        return Err(format!("unexpected {:?} in {text:?}", tokens[p.at]));
    }
    if v.is_finite() {
        Ok(v)
    } else {
        Err(format!("{text:?} is not a finite number"))
    }
}

#[derive(Clone, Debug, PartialEq)]
enum Token {
    Num(f64),
    Name(String),
    Op(char),
}

fn tokenize(text: &str) -> Result<Vec<Token>, String> {
    let mut out = Vec::new();
    let chars: Vec<char> = text.chars().collect();
    let mut i = 0;
    while i < chars.len() {
        let c = chars[i];
        if c.is_whitespace() {
            i += 1;
        } else if c.is_ascii_digit() || c == '.' {
            let start = i;
            while i < chars.len()
                && (chars[i].is_ascii_digit()
                    || chars[i] == '.'
                    || chars[i] == 'e'
                    || ((chars[i] == '-' || chars[i] == '+') && chars[i - 1] == 'e'))
            {
                i += 1;
            }
            let s: String = chars[start..i].iter().collect();
            out.push(Token::Num(
                s.parse().map_err(|_| format!("{s:?} is not a number"))?,
            ));
        } else if c.is_alphabetic() || c == '_' {
            let start = i;
            while i < chars.len() && (chars[i].is_alphanumeric() || chars[i] == '_') {
                i += 1;
            }
            out.push(Token::Name(chars[start..i].iter().collect()));
        } else if "+-*/()".contains(c) {
            out.push(Token::Op(c));
            i += 1;
        } else {
            return Err(format!(
                "{c:?} is not allowed in {text:?} (numbers, names, + - * / and brackets are)"
            ));
        }
    }
    Ok(out)
}

struct Parser<'a> {
    tokens: &'a [Token],
    at: usize,
    params: &'a BTreeMap<String, f64>,
}

impl Parser<'_> {
    fn peek(&self) -> Option<&Token> {
        self.tokens.get(self.at)
    }

    fn sum(&mut self) -> Result<f64, String> {
        let mut v = self.product()?;
        while let Some(Token::Op(c @ ('+' | '-'))) = self.peek().cloned() {
            self.at += 1;
            let r = self.product()?;
            v = if c == '+' { v + r } else { v - r };
        }
        Ok(v)
    }

    fn product(&mut self) -> Result<f64, String> {
        let mut v = self.atom()?;
        while let Some(Token::Op(c @ ('*' | '/'))) = self.peek().cloned() {
            self.at += 1;
            let r = self.atom()?;
            v = if c == '*' { v * r } else { v / r };
        }
        Ok(v)
    }

    fn atom(&mut self) -> Result<f64, String> {
        let t = self.peek().cloned().ok_or("the expression ends too soon")?;
        self.at += 1;
        match t {
            Token::Num(v) => Ok(v),
            Token::Name(f) if matches!(f.as_str(), "sqrt" | "sin" | "cos" | "tan") => {
                if self.peek() != Some(&Token::Op('(')) {
                    return Err(format!("{f} needs its argument in brackets: {f}(…)"));
                }
                let x = self.atom()?;
                Ok(match f.as_str() {
                    "sqrt" => x.sqrt(),
                    "sin" => x.to_radians().sin(),
                    "cos" => x.to_radians().cos(),
                    _ => x.to_radians().tan(),
                })
            }
            Token::Name(n) => self.params.get(&n).copied().ok_or_else(|| {
                format!(
                    "unknown parameter {n:?}; parameters: {}",
                    self.params.keys().cloned().collect::<Vec<_>>().join(", ")
                )
            }),
            Token::Op('-') => Ok(-self.atom()?),
            Token::Op('(') => {
                let v = self.sum()?;
                match self.peek() {
                    Some(Token::Op(')')) => {
                        self.at += 1;
                        Ok(v)
                    }
                    _ => Err("a bracket is not closed".into()),
                }
            }
            other => Err(format!("unexpected {other:?}")),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn arithmetic_over_parameters() {
        let p: BTreeMap<String, f64> = [("size_mm".to_string(), 10.0), ("gap".to_string(), 1.0)]
            .into_iter()
            .collect();
        assert_eq!(eval("size_mm / 2", &p), Ok(5.0));
        assert_eq!(eval("(size_mm - gap) / 3 * 2", &p), Ok(6.0));
        assert_eq!(eval("-0.5 * size_mm + 1e1", &p), Ok(5.0));
        assert!(eval("size * 2", &p)
            .unwrap_err()
            .contains("unknown parameter \"size\"; parameters: gap, size_mm"));
        assert!(eval("size_mm / 0", &p).is_err());
        assert!(eval("(size_mm", &p).is_err());
        assert!(eval("size_mm ^ 2", &p).is_err());
        assert!((eval("sqrt(2) * cos(45) * size_mm", &p).unwrap() - 10.0).abs() < 1e-12);
        assert!((eval("tan(45)", &p).unwrap() - 1.0).abs() < 1e-12);
    }
}
