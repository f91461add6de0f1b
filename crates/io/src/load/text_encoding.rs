//! method §11.4 a profile's `encoding`: the name checked, and a file in that encoding
//! decoded to UTF-8 before it is parsed, line ends and so line numbers unchanged.

use std::borrow::Cow;

use boresight_core::error::LoadError;
use encoding_rs::Encoding;

/// An ASCII-compatible text encoding a profile names (`windows-1252`, `latin-1`, …).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct TextEncoding(&'static Encoding);

/// What the messages list: the encodings vendor exports are found in.
pub const ENCODING_EXAMPLES: &str = "windows-1252, latin-1, iso-8859-15, utf-8";

impl TextEncoding {
    /// The encoding a profile's `encoding` names: any WHATWG label (as browsers accept
    /// them), and `latin-1`.
    ///
    /// # Errors
    /// An unknown name, or UTF-16 (whose line ends are not single bytes; a UTF-16 file
    /// with its byte-order mark is read without a profile).
    pub fn named(label: &str) -> Result<Self, String> {
        let trimmed = label.trim();
        // The WHATWG list spells it `latin1`; people write it with a hyphen.
        let lookup = if trimmed.eq_ignore_ascii_case("latin-1") {
            "latin1"
        } else {
            trimmed
        };
        match Encoding::for_label(lookup.as_bytes()) {
            Some(encoding) if encoding.is_ascii_compatible() => Ok(TextEncoding(encoding)),
            Some(_) => Err(format!(
                "`{label}` is not read through a profile: a UTF-16 file with its byte-order mark loads without one"
            )),
            None => Err(format!(
                "`{label}` is not an encoding Boresight knows (for example {ENCODING_EXAMPLES})"
            )),
        }
    }

    /// The encoding's canonical name (`windows-1252` for `latin-1` too: see the docs).
    #[must_use]
    pub fn name(self) -> &'static str {
        self.0.name()
    }

    /// The text of `bytes` as UTF-8. A file that starts with a byte-order mark is left
    /// as it is: the mark says what it is, whatever the profile assumed.
    ///
    /// # Errors
    /// A byte sequence this encoding does not have (a multi-byte encoding), at its line.
    pub fn decode<'a>(self, file: &str, bytes: &'a [u8]) -> Result<Cow<'a, [u8]>, LoadError> {
        if self.0 == encoding_rs::UTF_8 || Encoding::for_bom(bytes).is_some() {
            return Ok(Cow::Borrowed(bytes));
        }
        if let Some(text) = self.0.decode_without_bom_handling_and_without_replacement(bytes) {
            return Ok(match text {
                Cow::Borrowed(text) => Cow::Borrowed(text.as_bytes()),
                Cow::Owned(text) => Cow::Owned(text.into_bytes()),
            });
        }
        // Only multi-byte encodings get here; each line is decoded alone to find the
        // first bad one (their line feeds are single bytes: they are ASCII-compatible).
        let line = bytes
            .split(|&b| b == b'\n')
            .position(|line| {
                self.0
                    .decode_without_bom_handling_and_without_replacement(line)
                    .is_none()
            })
            .map_or(1, |i| i as u64 + 1);
        Err(LoadError::at(
            file,
            line,
            1,
            format!("line is not valid {}, the profile's `encoding`", self.name()),
        ))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn windows_1252_and_latin_1_decode_to_utf_8_and_unknown_names_are_refused() {
        let cp1252 = b"Zeit;H\xF6henwinkel_mil\n1;2\x80\n";
        for label in ["windows-1252", "cp1252", "Latin-1", "ISO-8859-1", "latin1"] {
            let encoding = TextEncoding::named(label).unwrap();
            assert_eq!(encoding.name(), "windows-1252", "{label}");
            let text = encoding.decode("f.csv", cp1252).unwrap();
            assert_eq!(
                std::str::from_utf8(&text).unwrap(),
                "Zeit;Höhenwinkel_mil\n1;2€\n"
            );
        }
        let utf8 = TextEncoding::named("utf-8").unwrap();
        assert_eq!(&utf8.decode("f.csv", b"a\xF6").unwrap()[..], b"a\xF6");
        assert!(
            TextEncoding::named("klingon")
                .unwrap_err()
                .contains("`klingon` is not an encoding")
        );
        assert!(TextEncoding::named("utf-16le").is_err());
        // A byte-order mark wins over the profile.
        let bom = "\u{feff}Höhe".as_bytes();
        assert_eq!(
            &TextEncoding::named("latin-1")
                .unwrap()
                .decode("f.csv", bom)
                .unwrap()[..],
            bom
        );
        let sjis = TextEncoding::named("shift_jis").unwrap();
        let err = sjis.decode("f.csv", b"a;b\n1;2\n\x81\n").unwrap_err();
        assert!(
            err.to_string()
                .starts_with("f.csv:3:1: line is not valid Shift_JIS"),
            "{err}"
        );
    }
}
