//! The HTTP side of the explorer: the page and its assets (embedded, no
//! build step, nothing fetched from a network), the JSON API with bounded
//! requests, and the server. It never writes a file.

use std::future::Future;
use std::sync::Arc;

use axum::body::Bytes;
use axum::extract::rejection::BytesRejection;
use axum::extract::Request;
use axum::extract::{DefaultBodyLimit, State};
use axum::http::{header, HeaderMap, HeaderValue, StatusCode, Uri};
use axum::middleware::{self, Next};
use axum::response::{IntoResponse, Response};
use axum::routing::{get, post};
use axum::Router;

use crate::api::{self, parse_request, ApiError, MAX_BODY_BYTES};
use crate::guard::{self, AllowedHosts, ServeOptions};
use crate::lineup::parse_lineup_request;
use crate::response::{asset, error, headers, json};
use crate::Explorer;

/// The page and its assets, embedded in the binary.
const INDEX_HTML: &str = include_str!("assets/index.html");
const EXPLORER_JS: &str = include_str!("assets/explorer.js");
const EXPLORER_CSS: &str = include_str!("assets/explorer.css");
const LINEUP_JS: &str = include_str!("assets/lineup.js");

/// Serves `explorer` on `listener` until `shutdown` resolves; the requests
/// in flight are finished first. Only requests for the listening address's
/// hosts are answered ([`AllowedHosts`]), and bodies must arrive within
/// `options`' time.
///
/// # Errors
/// The listener fails.
pub async fn serve(
    listener: tokio::net::TcpListener,
    explorer: Explorer,
    options: ServeOptions,
    shutdown: impl Future<Output = ()> + Send + 'static,
) -> std::io::Result<()> {
    let hosts = AllowedHosts::of(listener.local_addr()?);
    axum::serve(listener, router(Arc::new(explorer), hosts, options)).with_graceful_shutdown(shutdown).await
}

/// The explorer's routes: the page, its assets and the JSON API, for the
/// `hosts` allowed (421 otherwise). Request bodies are limited to
/// [`MAX_BODY_BYTES`] and to `options`' time (408 and a closed connection).
pub fn router(explorer: Arc<Explorer>, hosts: AllowedHosts, options: ServeOptions) -> Router {
    Router::new()
        .route("/", get(|| async { asset("text/html; charset=utf-8", INDEX_HTML) }))
        .route("/explorer.js", get(|| async { asset("text/javascript; charset=utf-8", EXPLORER_JS) }))
        .route("/explorer.css", get(|| async { asset("text/css; charset=utf-8", EXPLORER_CSS) }))
        .route("/lineup.js", get(|| async { asset("text/javascript; charset=utf-8", LINEUP_JS) }))
        .route("/api/session", get(session))
        .route("/api/evaluate", post(evaluate))
        .route("/api/sweep-file", post(sweep_file))
        .route("/api/lineup", get(lineup_info).post(lineup))
        .fallback(not_found)
        .method_not_allowed_fallback(method_not_allowed)
        .layer(DefaultBodyLimit::max(MAX_BODY_BYTES))
        // The outermost layer runs first: the host, then the announced
        // size (before a byte is read), then the body within its time.
        .layer(middleware::from_fn_with_state(options, guard::read_body_in_time))
        .layer(middleware::from_fn(refuse_announced_large_bodies))
        .layer(middleware::from_fn_with_state(hosts, guard::check_host))
        .with_state(explorer)
}

/// A body announced larger than the limit is refused before a byte of it is
/// read (and before `Expect: 100-continue` invites it); one that is not
/// announced is cut at the limit by [`DefaultBodyLimit`].
async fn refuse_announced_large_bodies(request: Request, next: Next) -> Response {
    let announced = request.headers().get(header::CONTENT_LENGTH).and_then(|v| v.to_str().ok()).and_then(|v| v.trim().parse::<u64>().ok());
    if let Some(bytes) = announced.filter(|b| *b > MAX_BODY_BYTES as u64) {
        return error(&ApiError {
            status: 413,
            field: None,
            error: format!("the request body ({bytes} bytes) is larger than the limit of {MAX_BODY_BYTES} bytes"),
        });
    }
    next.run(request).await
}

async fn session(State(explorer): State<Arc<Explorer>>) -> Response {
    json(StatusCode::OK, explorer.session_json().to_vec())
}

/// The body of a POST: JSON by its content type, within the body limit.
fn json_body(headers: &HeaderMap, body: Result<Bytes, BytesRejection>) -> Result<Bytes, ApiError> {
    let content_type = headers.get(header::CONTENT_TYPE).and_then(|v| v.to_str().ok()).unwrap_or("");
    if !content_type.trim_start().to_ascii_lowercase().starts_with("application/json") {
        return Err(ApiError {
            status: 415,
            field: None,
            error: format!("the request must be JSON (Content-Type: application/json), not `{content_type}`"),
        });
    }
    body.map_err(|rejection| ApiError {
        status: rejection.status().as_u16(),
        field: None,
        error: if rejection.status() == StatusCode::PAYLOAD_TOO_LARGE {
            format!("the request body is larger than the limit of {MAX_BODY_BYTES} bytes")
        } else {
            format!("cannot read the request body: {}", rejection.body_text())
        },
    })
}

/// The rigging request of a POST.
fn request(headers: &HeaderMap, body: Result<Bytes, BytesRejection>) -> Result<api::EvaluateRequest, ApiError> {
    parse_request(&json_body(headers, body)?)
}

async fn lineup_info(State(explorer): State<Arc<Explorer>>) -> Response {
    match serde_json::to_vec(&explorer.lineup_info()) {
        Ok(body) => json(StatusCode::OK, body),
        Err(e) => error(&ApiError { status: 500, field: None, error: format!("encoding the answer: {e}") }),
    }
}

async fn lineup(State(explorer): State<Arc<Explorer>>, headers: HeaderMap, body: Result<Bytes, BytesRejection>) -> Response {
    let answer = json_body(&headers, body).and_then(|b| parse_lineup_request(&b)).and_then(|r| explorer.lineup(&r));
    match answer
        .and_then(|a| serde_json::to_vec(&a).map_err(|e| ApiError { status: 500, field: None, error: format!("encoding the answer: {e}") }))
    {
        Ok(body) => json(StatusCode::OK, body),
        Err(e) => error(&e),
    }
}

async fn evaluate(State(explorer): State<Arc<Explorer>>, headers: HeaderMap, body: Result<Bytes, BytesRejection>) -> Response {
    match request(&headers, body).and_then(|r| explorer.evaluate(&r)).and_then(|a| api::encode(&a)) {
        Ok(body) => json(StatusCode::OK, body),
        Err(e) => error(&e),
    }
}

async fn sweep_file(State(explorer): State<Arc<Explorer>>, headers: HeaderMap, body: Result<Bytes, BytesRejection>) -> Response {
    match request(&headers, body).and_then(|r| explorer.sweep_file(&r)) {
        Ok(text) => {
            let name: String =
                explorer.info().name.chars().map(|c| if c.is_ascii_alphanumeric() || c == '-' || c == '_' { c } else { '_' }).collect();
            let disposition = HeaderValue::from_str(&format!("attachment; filename=\"{name}-rigging.ron\""))
                .unwrap_or_else(|_| HeaderValue::from_static("attachment; filename=\"rigging.ron\""));
            let mut response = (headers_for_text(), text).into_response();
            response.headers_mut().insert(header::CONTENT_DISPOSITION, disposition);
            response
        }
        Err(e) => error(&e),
    }
}

fn headers_for_text() -> [(header::HeaderName, HeaderValue); 4] {
    headers("text/plain; charset=utf-8")
}

async fn not_found(uri: Uri) -> Response {
    let e = ApiError { status: 404, field: None, error: format!("no such page or API: {}", uri.path()) };
    error(&e)
}

async fn method_not_allowed(method: axum::http::Method, uri: Uri) -> Response {
    let e = ApiError { status: 405, field: None, error: format!("{method} is not allowed on {}", uri.path()) };
    error(&e)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_page_loads_nothing_from_a_network() {
        for asset in [INDEX_HTML, EXPLORER_JS, EXPLORER_CSS, LINEUP_JS] {
            // The SVG namespace is a name, not a fetch.
            let asset = asset.replace("\"http://www.w3.org/2000/svg\"", "");
            assert!(!asset.contains("http://") && !asset.contains("https://") && !asset.contains("//cdn"), "an asset names a remote URL");
        }
        assert!(INDEX_HTML.contains("explorer.js") && INDEX_HTML.contains("explorer.css") && INDEX_HTML.contains("lineup.js"));
    }
}
