//! The harness's error: bad input (exit code 2) or a failure at run time (exit code 1). Bad
//! input that names what the user gave names it by its settings field ([`Message`]): the
//! libraries know fields, the binary knows how a field is spelled on its command line.

use fmi2::import::ImportError;
use std::borrow::Cow;
use std::fmt;

/// A piece of a [`Message`].
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum Part {
    Text(String),
    /// A settings field (`crack_position`, `out`, `bridge`, `in_process`): whatever the user
    /// set it with, an option of `tsd` or a field of a script.
    Field(Cow<'static, str>),
}

/// A message naming settings fields. [`Message::render`] writes each field as the caller
/// spells it; `Display` writes it as `` `field` ``.
///
/// ```
/// use harness_core::error::Message;
///
/// let m = Message::field("crack_position").text(" 25: must be at most span = 20");
/// assert_eq!(m.to_string(), "`crack_position` 25: must be at most span = 20");
/// let option = |f: &str| format!("--{}", f.replace('_', "-"));
/// assert_eq!(m.render(&option), "--crack-position 25: must be at most span = 20");
/// ```
#[derive(Clone, Debug, Default, PartialEq, Eq)]
pub struct Message(pub Vec<Part>);

impl Message {
    /// A message starting with the field `name`.
    pub fn field(name: impl Into<Cow<'static, str>>) -> Message {
        Message(vec![Part::Field(name.into())])
    }

    /// A message starting with `text`.
    pub fn text_first(text: impl Into<String>) -> Message {
        Message(vec![Part::Text(text.into())])
    }

    /// This message and then `text`.
    pub fn text(mut self, text: impl Into<String>) -> Message {
        self.0.push(Part::Text(text.into()));
        self
    }

    /// This message and then the field `name`.
    pub fn then_field(mut self, name: impl Into<Cow<'static, str>>) -> Message {
        self.0.push(Part::Field(name.into()));
        self
    }

    /// The text, each field written by `spell`.
    pub fn render(&self, spell: &dyn Fn(&str) -> String) -> String {
        self.0
            .iter()
            .map(|p| match p {
                Part::Text(t) => t.clone(),
                Part::Field(f) => spell(f),
            })
            .collect()
    }
}

impl From<String> for Message {
    fn from(text: String) -> Message {
        Message::text_first(text)
    }
}

impl Message {
    /// This message and then `other`.
    pub fn then(mut self, other: Message) -> Message {
        self.0.extend(other.0);
        self
    }

    /// Whether it names a field.
    pub fn names_a_field(&self) -> bool {
        self.0.iter().any(|p| matches!(p, Part::Field(_)))
    }
}

impl fmt::Display for Message {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(&self.render(&|field| format!("`{field}`")))
    }
}

/// An error of the harness, with the exit code the CLI uses.
#[derive(Debug, thiserror::Error)]
pub enum HarnessError {
    /// Bad user input (option value out of range …): exit code 2.
    #[error("{0}")]
    Usage(String),
    /// Bad user input named by its fields ([`Message`]): exit code 2.
    #[error("{0}")]
    Input(Message),
    /// Anything else (FMU failure, I/O): exit code 1.
    #[error("{0}")]
    Runtime(String),
}

impl HarnessError {
    pub fn exit_code(&self) -> u8 {
        match self {
            HarnessError::Usage(_) | HarnessError::Input(_) => 2,
            HarnessError::Runtime(_) => 1,
        }
    }

    /// Bad input: [`HarnessError::Input`] if `m` names a field, else [`HarnessError::Usage`].
    pub fn input(m: Message) -> HarnessError {
        if m.names_a_field() {
            HarnessError::Input(m)
        } else {
            HarnessError::Usage(m.to_string())
        }
    }

    /// Bad input in `field`: `` `field` {rest} `` (e.g. `rest` = " 1.5: must be in [0, 1)").
    pub fn field(field: impl Into<Cow<'static, str>>, rest: impl Into<String>) -> HarnessError {
        HarnessError::Input(Message::field(field).text(rest))
    }

    /// The text, each field of an [`HarnessError::Input`] written by `spell` (the binary:
    /// its option).
    pub fn render(&self, spell: &dyn Fn(&str) -> String) -> String {
        match self {
            HarnessError::Input(m) => m.render(spell),
            other => other.to_string(),
        }
    }

    /// Bad input in `field` about what this error says: `` `field` {text}{this error} `` (the
    /// file a field names, and what is wrong inside it).
    pub fn prefixed_field(self, field: &'static str, text: &str) -> HarnessError {
        let inner = match self {
            HarnessError::Input(m) => m,
            other => Message::text_first(other.to_string()),
        };
        HarnessError::Input(Message::field(field).text(text).then(inner))
    }
}

impl From<ImportError> for HarnessError {
    fn from(e: ImportError) -> Self {
        HarnessError::Runtime(e.to_string())
    }
}
