//! Errors at the edge: each failure is printed once, as a miette diagnostic with the source
//! line underlined where there is one, and mapped to the exit status.

use miette::{
    LabeledSpan, MietteDiagnostic, MietteError, MietteSpanContents, SourceCode, SourceSpan,
    SpanContents,
};
use screwkit_graph::{GraphError, Source};
use std::process::ExitCode;

/// A failure of a command.
pub enum CliError {
    /// Bad usage or input: exit status 2.
    Input(miette::Report),
    /// A computation that failed: exit status 1.
    Compute(miette::Report),
}

impl CliError {
    pub fn input(message: impl Into<String>, help: impl Into<String>) -> Self {
        let help = help.into();
        let mut d = MietteDiagnostic::new(message.into());
        if !help.is_empty() {
            d = d.with_help(help);
        }
        CliError::Input(miette::Report::new(d))
    }

    pub fn compute(message: impl Into<String>) -> Self {
        CliError::Compute(miette::Report::new(MietteDiagnostic::new(message.into())))
    }

    /// A graph-file error, with `file:line:column` in the message and the span underlined.
    pub fn graph(err: GraphError, source: Option<&Source>) -> Self {
        let location = match (source, &err.span) {
            (Some(src), Some(span)) => src.location(span.start),
            (Some(src), None) => src.name.clone(),
            (None, _) => "command line".to_string(),
        };
        let mut d = MietteDiagnostic::new(format!("{location}: {}", err.message))
            .with_code(format!("screwkit::{:?}", err.kind));
        if !err.help.is_empty() {
            d = d.with_help(err.help.clone());
        }
        if let (Some(_), Some(span)) = (source, &err.span) {
            d = d.with_label(LabeledSpan::at(span.clone(), err.label.clone()));
        }
        let report = miette::Report::new(d);
        CliError::Input(match source {
            Some(src) => report.with_source_code(CharColumns(src.clone())),
            None => report,
        })
    }
}

/// The library's error, rendered: a graph-file error with its span underlined, bad input with
/// its help, a failed computation. The first line is the error's `Display` either way.
impl From<screwkit_api::Error> for CliError {
    fn from(e: screwkit_api::Error) -> Self {
        match e {
            screwkit_api::Error::Graph { error, file } => CliError::graph(*error, file.as_ref()),
            screwkit_api::Error::Input { message, help } => CliError::input(message, help),
            screwkit_api::Error::Compute { message } => CliError::compute(message),
            screwkit_api::Error::Located(l) => {
                match CliError::located(&l.file, l.span, &l.message, &l.label, &l.help, &l.code) {
                    CliError::Input(r) if l.compute => CliError::Compute(r),
                    other => other,
                }
            }
        }
    }
}

impl CliError {
    /// An input error at `span` of a file that is not a graph file (a paper), located,
    /// underlined and coded as graph-file errors are.
    pub fn located(
        source: &Source,
        span: Option<std::ops::Range<usize>>,
        message: &str,
        label: &str,
        help: &str,
        code: &str,
    ) -> Self {
        let location = span
            .as_ref()
            .map_or_else(|| source.name.clone(), |s| source.location(s.start));
        let mut d = MietteDiagnostic::new(format!("{location}: {message}"))
            .with_code(format!("screwkit::{code}"));
        if !help.is_empty() {
            d = d.with_help(help.to_string());
        }
        match span {
            Some(span) => {
                d = d.with_label(LabeledSpan::at(span, label.to_string()));
                CliError::Input(
                    miette::Report::new(d).with_source_code(CharColumns(source.clone())),
                )
            }
            None => CliError::Input(miette::Report::new(d)),
        }
    }
}

/// A graph file as miette's source code, named, with columns counted in characters: miette
/// counts bytes, and the `[file:line:column]` over the shown line must be the message's
/// (`Source::line_col`) even after an `ü` or a `–` on the same line.
struct CharColumns(Source);

impl SourceCode for CharColumns {
    fn read_span<'a>(
        &'a self,
        span: &SourceSpan,
        context_lines_before: usize,
        context_lines_after: usize,
    ) -> Result<Box<dyn SpanContents<'a> + 'a>, MietteError> {
        let text = &self.0.text;
        let c = text.read_span(span, context_lines_before, context_lines_after)?;
        let column = text.get(..c.span().offset()).map_or(c.column(), |before| {
            let line_start = before.rfind('\n').map_or(0, |i| i + 1);
            before[line_start..].chars().count()
        });
        Ok(Box::new(MietteSpanContents::new_named(
            self.0.name.clone(),
            c.data(),
            *c.span(),
            c.line(),
            column,
            c.line_count(),
        )))
    }
}

/// Install the report handler. miette captures the handler when a report is *made*, so this
/// runs first in `main`, before any error exists.
pub fn install() {
    let _ = miette::set_hook(Box::new(|_| {
        Box::new(
            miette::MietteHandlerOpts::new()
                .terminal_links(false)
                .width(100)
                // No wrapping: textwrap breaks a long path at its hyphens and slashes, and a
                // `file:line:column` split over two lines is no longer a location an editor or
                // a script can read. Terminals wrap long lines themselves.
                .wrap_lines(false)
                .build(),
        )
    }));
}

/// Print the error once on stderr and return its exit status.
pub fn report(err: CliError) -> ExitCode {
    match err {
        CliError::Input(r) => {
            eprintln!("{r:?}");
            ExitCode::from(2)
        }
        CliError::Compute(r) => {
            eprintln!("{r:?}");
            ExitCode::from(1)
        }
    }
}
