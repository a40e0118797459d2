//! The FMU's `resources/` folder as the master names it: FMI 2.0's
//! `fmuResourceLocation` (a URI, `file:///C:/fmu/resources` or
//! `file:///tmp/fmu/resources/`; section 2.1.5) and FMI 3.0's `resourcePath` (a native
//! path ending in a separator; section 2.3.1). A model that needs a file from it is
//! built from the folder ([`crate::models::instantiate`]).

use std::path::PathBuf;

/// The local folder of a `file:` URI (percent-escapes decoded, `localhost` accepted);
/// None for another scheme, a remote host or a malformed escape.
pub fn from_uri(uri: &str) -> Option<PathBuf> {
    let rest = uri.strip_prefix("file:")?;
    let path = match rest.strip_prefix("//") {
        // file://host/path: only the local host
        Some(authority) => {
            let slash = authority.find('/')?;
            let host = &authority[..slash];
            if !(host.is_empty() || host.eq_ignore_ascii_case("localhost")) {
                return None;
            }
            &authority[slash..]
        }
        // file:/path
        None => rest,
    };
    let decoded = percent_decode(path)?;
    // file:///C:/dir on Windows: the drive letter follows the slash
    let bytes = decoded.as_bytes();
    let windows_drive = bytes.len() >= 3 && bytes[0] == b'/' && bytes[2] == b':';
    let native = if windows_drive && cfg!(windows) {
        decoded[1..].to_string()
    } else {
        decoded
    };
    Some(PathBuf::from(native))
}

/// FMI 3.0's resourcePath: a native path, None when empty.
pub fn from_path(path: &str) -> Option<PathBuf> {
    (!path.is_empty()).then(|| PathBuf::from(path))
}

fn percent_decode(s: &str) -> Option<String> {
    let mut out = Vec::with_capacity(s.len());
    let mut bytes = s.bytes();
    while let Some(b) = bytes.next() {
        if b == b'%' {
            let hex = [bytes.next()?, bytes.next()?];
            let text = std::str::from_utf8(&hex).ok()?;
            out.push(u8::from_str_radix(text, 16).ok()?);
        } else {
            out.push(b);
        }
    }
    String::from_utf8(out).ok()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn file_uris_give_their_local_folder() {
        let p = |s: &str| from_uri(s).map(|p| p.to_string_lossy().into_owned());
        assert_eq!(
            p("file:///tmp/fmu/resources/"),
            Some("/tmp/fmu/resources/".into())
        );
        assert_eq!(
            p("file:/tmp/a%20b/resources"),
            Some("/tmp/a b/resources".into())
        );
        assert_eq!(p("file://localhost/tmp/x"), Some("/tmp/x".into()));
        assert_eq!(p("file:///tmp/caf%C3%A9"), Some("/tmp/café".into()));
        // another host, another scheme, a broken escape: no local folder
        assert_eq!(p("file://server/share/x"), None);
        assert_eq!(p("http://example.com/resources"), None);
        assert_eq!(p("file:///tmp/%zz"), None);
        assert_eq!(p("file:///tmp/%4"), None);
        assert_eq!(from_path(""), None);
        assert_eq!(from_path("/tmp/r/"), Some(PathBuf::from("/tmp/r/")));
    }
}
