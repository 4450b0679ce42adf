//! A minimal JSON emitter for the per-frame log messages: pre-escaped keys and
//! cached fragments are copied, and only the numbers that change are formatted
//! (with serde_json's own formatter, so the text is what serde would write).

use serde::Serialize;

/// JSON text written into a reused buffer.
pub struct JsonOut<'a> {
    pub bytes: &'a mut Vec<u8>,
}

impl<'a> JsonOut<'a> {
    pub fn new(bytes: &'a mut Vec<u8>) -> Self {
        Self { bytes }
    }

    /// Copy `text`, which must already be valid JSON at this point.
    #[inline]
    pub fn raw(&mut self, text: &str) -> &mut Self {
        self.bytes.extend_from_slice(text.as_bytes());
        self
    }

    /// A number (or any value) as serde_json writes it: non-finite floats become `null`.
    #[inline]
    pub fn value<T: Serialize + ?Sized>(&mut self, value: &T) -> &mut Self {
        serde_json::to_writer(&mut *self.bytes, value).expect("writing JSON to memory cannot fail");
        self
    }

    /// An f64, with the two values scenes repeat most written without formatting.
    #[inline]
    pub fn f64(&mut self, value: f64) -> &mut Self {
        if value.to_bits() == 0.0f64.to_bits() {
            self.raw("0.0")
        } else if value == 1.0 {
            self.raw("1.0")
        } else {
            self.value(&value)
        }
    }

    #[inline]
    pub fn f32(&mut self, value: f32) -> &mut Self {
        self.value(&value)
    }

    #[inline]
    pub fn uint(&mut self, value: u64) -> &mut Self {
        self.value(&value)
    }

    /// A JSON string, escaped.
    #[inline]
    pub fn string(&mut self, text: &str) -> &mut Self {
        self.value(text)
    }

    /// `null` or the number.
    #[inline]
    pub fn optional_f64(&mut self, value: Option<f64>) -> &mut Self {
        match value {
            Some(v) => self.f64(v),
            None => self.raw("null"),
        }
    }

    /// `null` or the number.
    #[inline]
    pub fn optional_uint(&mut self, value: Option<usize>) -> &mut Self {
        match value {
            Some(v) => self.uint(v as u64),
            None => self.raw("null"),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn numbers_and_strings_match_serde() {
        let mut bytes = Vec::new();
        let mut out = JsonOut::new(&mut bytes);
        out.raw("[")
            .f64(0.0)
            .raw(",")
            .f64(-0.0)
            .raw(",")
            .f64(1.0)
            .raw(",")
            .f64(f64::NAN)
            .raw(",")
            .f32(0.1)
            .raw(",")
            .string("a \"b\"")
            .raw(",")
            .optional_uint(None)
            .raw("]");
        let expected = serde_json::to_string(&(
            0.0f64,
            -0.0f64,
            1.0f64,
            f64::NAN,
            0.1f32,
            "a \"b\"",
            None::<usize>,
        ))
        .unwrap();
        assert_eq!(String::from_utf8(bytes).unwrap(), expected);
    }
}
