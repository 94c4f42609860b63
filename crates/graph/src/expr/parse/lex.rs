//! The lexer: numbers, identifiers, operators and parentheses, each with its span.

use super::*;

#[derive(Clone, Copy, Debug, PartialEq)]
pub(super) enum Tok {
    Num(f64),
    Ident,
    Plus,
    Minus,
    Star,
    Slash,
    Caret,
    LParen,
    RParen,
    Comma,
    End,
}

#[derive(Clone, Debug)]
pub(super) struct Token {
    pub(super) tok: Tok,
    pub(super) span: Span,
}

pub(super) struct Lexer<'a> {
    pub(super) src: &'a str,
    pos: usize,
}

impl<'a> Lexer<'a> {
    /// A lexer at the start of `src`.
    pub(super) fn new(src: &'a str) -> Self {
        Self { src, pos: 0 }
    }

    fn peek_byte(&self) -> Option<u8> {
        self.src.as_bytes().get(self.pos).copied()
    }

    fn eat_digits(&mut self) -> usize {
        let start = self.pos;
        while self.peek_byte().is_some_and(|b| b.is_ascii_digit()) {
            self.pos += 1;
        }
        self.pos - start
    }

    pub(super) fn next_token(&mut self) -> Result<Token, ParseError> {
        while let Some(c) = self.src[self.pos..].chars().next() {
            if !c.is_whitespace() {
                break;
            }
            self.pos += c.len_utf8();
        }
        let start = self.pos;
        let Some(c) = self.src[self.pos..].chars().next() else {
            return Ok(Token {
                tok: Tok::End,
                span: start..start,
            });
        };
        let single = |tok| Token {
            tok,
            span: start..start + 1,
        };
        let tok = match c {
            '0'..='9' | '.' => return self.number(),
            'a'..='z' | 'A'..='Z' | '_' => {
                while self
                    .peek_byte()
                    .is_some_and(|b| b.is_ascii_alphanumeric() || b == b'_')
                {
                    self.pos += 1;
                }
                return Ok(Token {
                    tok: Tok::Ident,
                    span: start..self.pos,
                });
            }
            '+' => single(Tok::Plus),
            '-' => single(Tok::Minus),
            '*' => single(Tok::Star),
            '/' => single(Tok::Slash),
            '^' => single(Tok::Caret),
            '(' => single(Tok::LParen),
            ')' => single(Tok::RParen),
            ',' => single(Tok::Comma),
            _ => {
                return err(
                    format!("unexpected character `{c}`"),
                    start..start + c.len_utf8(),
                    "expressions are made of numbers, names, `+ - * / ^`, parentheses and commas",
                );
            }
        };
        self.pos += 1;
        Ok(tok)
    }

    fn number(&mut self) -> Result<Token, ParseError> {
        let start = self.pos;
        let mut digits = self.eat_digits();
        if self.peek_byte() == Some(b'.') {
            self.pos += 1;
            digits += self.eat_digits();
        }
        if digits == 0 {
            return err(
                "a lone `.` is not a number",
                start..self.pos,
                "write a digit before or after it, as in `0.5` or `.5`",
            );
        }
        if matches!(self.peek_byte(), Some(b'e' | b'E')) {
            self.pos += 1;
            if matches!(self.peek_byte(), Some(b'+' | b'-')) {
                self.pos += 1;
            }
            if self.eat_digits() == 0 {
                let text = &self.src[start..self.pos];
                return err(
                    format!("malformed number `{text}`"),
                    start..self.pos,
                    "an exponent needs digits, as in `1e-3`",
                );
            }
        }
        let span = start..self.pos;
        let text = &self.src[span.clone()];
        match text.parse::<f64>() {
            Ok(x) if x.is_finite() => Ok(Token {
                tok: Tok::Num(x),
                span,
            }),
            Ok(_) => err(
                format!("number `{text}` is too large"),
                span,
                "numbers must be smaller than about 1.8e308",
            ),
            Err(_) => err(
                format!("malformed number `{text}`"),
                span,
                "write numbers as `2`, `2.5`, `.5` or `1e-3`",
            ),
        }
    }
}
