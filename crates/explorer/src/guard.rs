//! What the server accepts before a request reaches the API: the `Host`
//! it was sent to, and a body that arrives in time.
//!
//! * **Host.** The explorer has no login, and a page of any web site can
//!   make a browser send requests to `127.0.0.1`: through a name that
//!   resolves there (DNS rebinding) they would even be same-origin. Such a
//!   request carries the attacker's name in its `Host` header, so only the
//!   names of this machine's loopback are answered (`127.0.0.1`, `localhost`,
//!   `[::1]`, with the server's port), and the address given to `--bind`;
//!   bound to every address (`0.0.0.0`, `::`), any IP address literal (a
//!   name typed by nobody cannot rebind). Anything else: 421 with a message.
//! * **Body time.** A body is read to its end within
//!   [`ServeOptions::body_timeout`], or the answer is 408 and the connection
//!   is closed: a client that sends half a body and waits holds nothing open.

use std::net::{IpAddr, SocketAddr};
use std::time::Duration;

use axum::body::Body;
use axum::extract::{Request, State};
use axum::http::{header, HeaderValue};
use axum::middleware::Next;
use axum::response::Response;

use crate::api::{ApiError, MAX_BODY_BYTES};

/// How the server guards itself (`rowdyn serve`'s flags).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ServeOptions {
    /// The longest a request body may take to arrive.
    pub body_timeout: Duration,
}

impl ServeOptions {
    /// The default time for a request body: ample for the API's few
    /// hundred bytes on any link, short for a connection held open.
    pub const DEFAULT_BODY_TIMEOUT: Duration = Duration::from_secs(10);
}

impl Default for ServeOptions {
    fn default() -> Self {
        ServeOptions { body_timeout: ServeOptions::DEFAULT_BODY_TIMEOUT }
    }
}

/// The hosts a server listening on one address answers.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct AllowedHosts {
    /// The listening address (its port is every allowed host's port).
    address: SocketAddr,
}

impl AllowedHosts {
    /// The hosts of a server listening on `address`.
    pub fn of(address: SocketAddr) -> AllowedHosts {
        AllowedHosts { address }
    }

    /// Whether a request whose `Host` header is `host` is answered.
    pub fn allows(&self, host: &str) -> bool {
        let Some((name, port)) = split_authority(host.trim()) else { return false };
        let port_ok = match port {
            Some(p) => p.parse::<u16>().ok() == Some(self.address.port()),
            // No port: the scheme's default.
            None => self.address.port() == 80,
        };
        if !port_ok {
            return false;
        }
        if name.eq_ignore_ascii_case("localhost") {
            return true;
        }
        let Ok(ip) = name.parse::<IpAddr>() else { return false };
        ip.is_loopback() || ip == self.address.ip() || self.address.ip().is_unspecified()
    }

    /// The message of a refused host.
    fn refusal(&self, host: Option<&str>) -> String {
        let port = self.address.port();
        let given = host.map_or_else(|| "no Host header".to_owned(), |h| format!("Host `{h}`"));
        let mut names = format!("127.0.0.1:{port}, localhost:{port} or [::1]:{port}");
        let ip = self.address.ip();
        if ip.is_unspecified() {
            names.push_str(&format!(", or any IP address with port {port}"));
        } else if !ip.is_loopback() {
            names.push_str(&format!(", or {}", self.address));
        }
        format!(
            "this explorer answers requests for {names}, not {given}: a page of another site \
             reaching this server through its own name (DNS rebinding) is refused"
        )
    }
}

/// `name` and `port` of an authority `name[:port]` or `[v6][:port]`.
fn split_authority(host: &str) -> Option<(&str, Option<&str>)> {
    if let Some(rest) = host.strip_prefix('[') {
        let (ip, after) = rest.split_once(']')?;
        return match after {
            "" => Some((ip, None)),
            _ => Some((ip, Some(after.strip_prefix(':')?))),
        };
    }
    match host.rsplit_once(':') {
        // A bare IPv6 address has colons but no port.
        Some((name, _)) if name.contains(':') => None,
        Some((name, port)) => Some((name, Some(port))),
        None => Some((host, None)),
    }
}

/// Refuses a request for any host but the allowed ones (421).
pub(crate) async fn check_host(State(allowed): State<AllowedHosts>, request: Request, next: Next) -> Response {
    let host = request.headers().get(header::HOST).map(|v| v.to_str().unwrap_or("(not text)"));
    if host.is_some_and(|h| allowed.allows(h)) {
        return next.run(request).await;
    }
    let message = allowed.refusal(host);
    crate::response::error(&ApiError { status: 421, field: None, error: message })
}

/// Reads the whole body within the time limit (and the size limit) before
/// the request goes on; 408 and a closed connection when it does not come.
pub(crate) async fn read_body_in_time(State(options): State<ServeOptions>, request: Request, next: Next) -> Response {
    let (parts, body) = request.into_parts();
    match tokio::time::timeout(options.body_timeout, axum::body::to_bytes(body, MAX_BODY_BYTES)).await {
        Ok(Ok(bytes)) => next.run(Request::from_parts(parts, Body::from(bytes))).await,
        Ok(Err(e)) => {
            let too_large = e.into_inner().downcast_ref::<http_body_util::LengthLimitError>().is_some();
            let (status, error) = if too_large {
                (413, format!("the request body is larger than the limit of {MAX_BODY_BYTES} bytes"))
            } else {
                (400, "cannot read the request body: the connection broke off".to_owned())
            };
            closing(crate::response::error(&ApiError { status, field: None, error }))
        }
        Err(_) => closing(crate::response::error(&ApiError {
            status: 408,
            field: None,
            error: format!("the request body did not arrive within {} s", options.body_timeout.as_secs_f64()),
        })),
    }
}

/// The answer with `Connection: close`: the rest of a body is not waited for.
fn closing(mut response: Response) -> Response {
    response.headers_mut().insert(header::CONNECTION, HeaderValue::from_static("close"));
    response
}

#[cfg(test)]
mod tests {
    use super::*;

    fn at(address: &str) -> AllowedHosts {
        AllowedHosts::of(address.parse().expect("address"))
    }

    #[test]
    fn only_loopback_names_with_the_port_are_allowed() {
        let local = at("127.0.0.1:8015");
        for host in ["127.0.0.1:8015", "localhost:8015", "LocalHost:8015", "[::1]:8015", " localhost:8015 "] {
            assert!(local.allows(host), "{host}");
        }
        for host in ["evil.example", "evil.example:8015", "127.0.0.1:8016", "localhost", "127.0.0.1", "[::1]", "::1", "", ":8015"] {
            assert!(!local.allows(host), "{host}");
        }
        assert!(at("127.0.0.1:80").allows("localhost"));
        assert!(at("[::1]:8015").allows("[::1]:8015"));
    }

    #[test]
    fn a_bound_address_is_allowed_and_every_address_allows_ip_literals() {
        let lan = at("192.0.2.7:8015");
        assert!(lan.allows("192.0.2.7:8015") && lan.allows("localhost:8015"));
        assert!(!lan.allows("192.0.2.8:8015") && !lan.allows("rowing.example:8015"));
        let any = at("0.0.0.0:8015");
        assert!(any.allows("192.0.2.8:8015") && any.allows("[2001:db8::1]:8015"));
        assert!(!any.allows("evil.example:8015"));
        assert!(any.refusal(Some("evil.example:8015")).contains("any IP address"));
    }
}
