//! Parsing of the `fmuResourceLocation` URI of `fmi2Instantiate` into a directory path
//! (RFC 8089 file URIs: `file:/p`, `file:///p`, `file://localhost/p`, percent-encoding).

use std::path::PathBuf;
use thiserror::Error;

/// Why a resource location could not be turned into a path.
#[derive(Clone, Debug, Error, PartialEq, Eq)]
pub enum ResourceUriError {
    /// Not a `file:` URI.
    #[error("resource location {0:?} is not a file: URI")]
    NotFileScheme(String),
    /// A remote host was named.
    #[error("resource location {0:?} names a remote host")]
    RemoteHost(String),
    /// Invalid `%XX` escape or non-UTF-8 result.
    #[error("resource location {0:?} has an invalid percent-encoding")]
    BadEncoding(String),
}

/// Decodes `%XX` escapes (RFC 3986 §2.1).
pub fn percent_decode(text: &str) -> Option<String> {
    let bytes = text.as_bytes();
    let mut out = Vec::with_capacity(bytes.len());
    let mut i = 0;
    while i < bytes.len() {
        if bytes[i] == b'%' {
            let hex = text.get(i + 1..i + 3)?;
            out.push(u8::from_str_radix(hex, 16).ok()?);
            i += 3;
        } else {
            out.push(bytes[i]);
            i += 1;
        }
    }
    String::from_utf8(out).ok()
}

/// The directory a `file:` resource URI points to, without trailing slash (RFC 8089).
pub fn parse_resource_location(uri: &str) -> Result<PathBuf, ResourceUriError> {
    let rest = uri
        .strip_prefix("file:")
        .or_else(|| uri.strip_prefix("FILE:"))
        .ok_or_else(|| ResourceUriError::NotFileScheme(uri.to_owned()))?;
    let path = if let Some(authority_and_path) = rest.strip_prefix("//") {
        let slash = authority_and_path
            .find('/')
            .unwrap_or(authority_and_path.len());
        let host = &authority_and_path[..slash];
        if !(host.is_empty() || host.eq_ignore_ascii_case("localhost")) {
            return Err(ResourceUriError::RemoteHost(uri.to_owned()));
        }
        &authority_and_path[slash..]
    } else {
        rest
    };
    let decoded =
        percent_decode(path).ok_or_else(|| ResourceUriError::BadEncoding(uri.to_owned()))?;
    let trimmed = decoded.trim_end_matches('/');
    Ok(PathBuf::from(if trimmed.is_empty() {
        "/"
    } else {
        trimmed
    }))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn accepts_every_file_uri_form() {
        let expected = PathBuf::from("/tmp/my fmu/resources");
        for uri in [
            "file:///tmp/my%20fmu/resources",
            "file:///tmp/my%20fmu/resources/",
            "file:/tmp/my%20fmu/resources",
            "file://localhost/tmp/my%20fmu/resources/",
            "file:/tmp/my fmu/resources",
        ] {
            assert_eq!(parse_resource_location(uri), Ok(expected.clone()), "{uri}");
        }
    }

    #[test]
    fn rejects_other_schemes_hosts_and_bad_escapes() {
        assert!(matches!(
            parse_resource_location("http://x/y"),
            Err(ResourceUriError::NotFileScheme(_))
        ));
        assert!(matches!(
            parse_resource_location("file://server/share"),
            Err(ResourceUriError::RemoteHost(_))
        ));
        assert!(matches!(
            parse_resource_location("file:///a%2"),
            Err(ResourceUriError::BadEncoding(_))
        ));
        assert!(matches!(
            parse_resource_location("file:///a%zz"),
            Err(ResourceUriError::BadEncoding(_))
        ));
        assert!(matches!(
            parse_resource_location("file:///a%ff"),
            Err(ResourceUriError::BadEncoding(_))
        ));
    }

    #[test]
    fn root_stays_root() {
        assert_eq!(parse_resource_location("file:///"), Ok(PathBuf::from("/")));
    }
}
