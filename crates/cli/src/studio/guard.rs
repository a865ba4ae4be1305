//! What every request must show before a handler sees it, and the headers every answer
//! carries.
//!
//! The studio listens on the user's machine, where any web page they visit can send it
//! requests: a `no-cors` POST from another origin, or a script on a name rebound to
//! 127.0.0.1. So a request is answered only when its `Host` is an address the studio
//! serves (which a rebound name is not), a POST only when it comes from the studio's own
//! origin (or from no browser at all) and says it is JSON (which a cross-origin page can
//! send only after a preflight the studio never grants), and nothing from another site is
//! answered but a plain visit to the page.

use std::net::{IpAddr, SocketAddr};
use std::sync::Arc;

use axum::extract::{Request, State};
use axum::http::{header, HeaderMap, HeaderValue, Method, StatusCode};
use axum::middleware::Next;
use axum::response::{IntoResponse, Response};

use super::Refusal;

/// The page's Content-Security-Policy: its own script, style and pictures only, no
/// inline script, no framing by another page, no form posted anywhere.
pub const POLICY: &str = "default-src 'none'; script-src 'self'; style-src 'self'; img-src 'self' blob: data:; connect-src 'self'; frame-ancestors 'none'; base-uri 'none'; form-action 'none'";

/// The addresses a request's `Host` may name: the port the studio listens on, at a
/// loopback name, at the address it was told to listen on, or, when it listens on every
/// address, at any IP address (a name could be rebound; a literal address cannot).
#[derive(Debug, Clone)]
pub struct Hosts {
    port: u16,
    bound: IpAddr,
}

impl Hosts {
    /// The hosts of a studio listening at `addr`.
    pub fn of(addr: SocketAddr) -> Self {
        Hosts {
            port: addr.port(),
            bound: addr.ip(),
        }
    }

    /// The address to give the user.
    pub fn url(&self) -> String {
        let ip = if self.bound.is_unspecified() {
            IpAddr::from([127, 0, 0, 1])
        } else {
            self.bound
        };
        format!("http://{}/", SocketAddr::new(ip, self.port))
    }

    /// Whether `host` (a `Host` header's value) names this studio.
    pub fn allows(&self, host: &str) -> bool {
        let Some((name, port)) = split_host(host) else {
            return false;
        };
        if port != self.port {
            return false;
        }
        if name.eq_ignore_ascii_case("localhost") {
            return true;
        }
        let Ok(ip) = name.parse::<IpAddr>() else {
            return false;
        };
        ip.is_loopback() || ip == self.bound || self.bound.is_unspecified()
    }
}

/// `name:port` or `[v6]:port` split, the brackets taken off; `None` without a port.
fn split_host(host: &str) -> Option<(&str, u16)> {
    let (name, port) = host.rsplit_once(':')?;
    let port = port.parse().ok()?;
    let name = match name.strip_prefix('[') {
        Some(rest) => rest.strip_suffix(']')?,
        None if name.contains(':') => return None,
        None => name,
    };
    Some((name, port))
}

fn forbidden(why: &str) -> Response {
    Refusal(StatusCode::FORBIDDEN, why.to_string()).into_response()
}

/// Refuses what does not come from the studio's own page (see the module's doc), and
/// adds the safety headers to every answer.
pub async fn guard(State(hosts): State<Arc<Hosts>>, request: Request, next: Next) -> Response {
    let mut answer = match refusal(
        &hosts,
        request.method(),
        request.uri().path(),
        request.headers(),
    ) {
        Some(r) => r,
        None => next.run(request).await,
    };
    let h = answer.headers_mut();
    for (name, value) in [
        (header::X_CONTENT_TYPE_OPTIONS, "nosniff"),
        (header::X_FRAME_OPTIONS, "DENY"),
        (header::REFERRER_POLICY, "no-referrer"),
        (header::CONTENT_SECURITY_POLICY, POLICY),
    ] {
        h.insert(name, HeaderValue::from_static(value));
    }
    h.insert(
        "cross-origin-resource-policy",
        HeaderValue::from_static("same-origin"),
    );
    h.insert(
        "cross-origin-opener-policy",
        HeaderValue::from_static("same-origin"),
    );
    answer
}

/// Why a request is refused before it is read, if it is.
fn refusal(hosts: &Hosts, method: &Method, path: &str, headers: &HeaderMap) -> Option<Response> {
    let text = |name: header::HeaderName| headers.get(name).and_then(|v| v.to_str().ok());
    let host = text(header::HOST).unwrap_or("");
    if !hosts.allows(host) {
        return Some(forbidden(&format!(
            "this studio answers only at {} (the request was for {host:?})",
            hosts.url()
        )));
    }
    // A visit to the page from a link elsewhere is fine; anything else from another site
    // (a picture, a script, a form, a fetch) is not.
    let site = headers
        .get("sec-fetch-site")
        .and_then(|v| v.to_str().ok())
        .unwrap_or("none");
    let visit = method == Method::GET
        && path == "/"
        && headers.get("sec-fetch-mode").and_then(|v| v.to_str().ok()) == Some("navigate");
    if !matches!(site, "same-origin" | "none") && !visit {
        return Some(forbidden("the studio answers only its own page"));
    }
    if method == Method::GET || method == Method::HEAD {
        return None;
    }
    if let Some(origin) = text(header::ORIGIN) {
        if origin != format!("http://{host}") {
            return Some(forbidden(&format!(
                "a request from {origin:?}: the studio answers only its own page"
            )));
        }
    }
    let json = text(header::CONTENT_TYPE)
        .and_then(|t| t.split(';').next())
        .is_some_and(|t| t.trim().eq_ignore_ascii_case("application/json"));
    if !json {
        return Some(
            Refusal(
                StatusCode::UNSUPPORTED_MEDIA_TYPE,
                "a request's body must be JSON (Content-Type: application/json)".into(),
            )
            .into_response(),
        );
    }
    None
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_loopback_studio_answers_only_its_loopback_names() {
        let h = Hosts::of("127.0.0.1:8780".parse().unwrap());
        for ok in [
            "127.0.0.1:8780",
            "localhost:8780",
            "LOCALHOST:8780",
            "[::1]:8780",
        ] {
            assert!(h.allows(ok), "{ok}");
        }
        for no in [
            "127.0.0.1:8781",
            "127.0.0.1",
            "evil.example:8780",
            "127.0.0.1.evil.example:8780",
            "192.168.1.5:8780",
            "[::1]8780",
            "",
            "::1:8780",
        ] {
            assert!(!h.allows(no), "{no}");
        }
        assert_eq!(h.url(), "http://127.0.0.1:8780/");
    }

    #[test]
    fn a_studio_on_every_address_answers_any_address_but_no_name() {
        let h = Hosts::of("0.0.0.0:9000".parse().unwrap());
        assert!(h.allows("192.168.1.5:9000"));
        assert!(h.allows("localhost:9000"));
        assert!(!h.allows("studio.example:9000"));
        let h = Hosts::of("10.0.0.2:9000".parse().unwrap());
        assert!(h.allows("10.0.0.2:9000"));
        assert!(!h.allows("10.0.0.3:9000"));
    }

    fn headers(pairs: &[(&'static str, &str)]) -> HeaderMap {
        let mut h = HeaderMap::new();
        for (k, v) in pairs {
            h.insert(*k, HeaderValue::from_str(v).unwrap());
        }
        h
    }

    #[test]
    fn posts_need_the_own_origin_and_json() {
        let h = Hosts::of("127.0.0.1:8780".parse().unwrap());
        let status = |m: Method, pairs: &[(&'static str, &str)]| {
            refusal(&h, &m, "/api/build", &headers(pairs)).map(|r| r.status())
        };
        let host = ("host", "127.0.0.1:8780");
        let json = ("content-type", "application/json");
        assert_eq!(status(Method::POST, &[host, json]), None);
        assert_eq!(
            status(
                Method::POST,
                &[host, json, ("origin", "http://127.0.0.1:8780")]
            ),
            None
        );
        assert_eq!(
            status(
                Method::POST,
                &[host, json, ("origin", "http://evil.example")]
            ),
            Some(StatusCode::FORBIDDEN)
        );
        assert_eq!(
            status(Method::POST, &[host, ("content-type", "text/plain")]),
            Some(StatusCode::UNSUPPORTED_MEDIA_TYPE)
        );
        assert_eq!(
            status(Method::POST, &[host]),
            Some(StatusCode::UNSUPPORTED_MEDIA_TYPE)
        );
        assert_eq!(
            status(Method::GET, &[host, ("sec-fetch-site", "cross-site")]),
            Some(StatusCode::FORBIDDEN)
        );
        assert_eq!(
            status(Method::GET, &[("host", "evil.example:8780")]),
            Some(StatusCode::FORBIDDEN)
        );
        // A link from elsewhere opens the page.
        let visit = headers(&[
            host,
            ("sec-fetch-site", "cross-site"),
            ("sec-fetch-mode", "navigate"),
        ]);
        assert!(refusal(&h, &Method::GET, "/", &visit).is_none());
    }
}
