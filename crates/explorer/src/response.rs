//! The explorer's answers as HTTP responses: the headers every answer
//! carries, and JSON bodies, assets and errors with them.

use axum::http::{header, HeaderValue, StatusCode};
use axum::response::{IntoResponse, Response};

use crate::api::ApiError;

/// Headers of every answer: nothing cached, nothing sniffed, nothing loaded
/// from anywhere but this server.
pub(crate) fn headers(content_type: &'static str) -> [(header::HeaderName, HeaderValue); 4] {
    [
        (header::CONTENT_TYPE, HeaderValue::from_static(content_type)),
        (header::CACHE_CONTROL, HeaderValue::from_static("no-store")),
        (header::X_CONTENT_TYPE_OPTIONS, HeaderValue::from_static("nosniff")),
        (
            header::CONTENT_SECURITY_POLICY,
            HeaderValue::from_static("default-src 'self'; img-src 'self' data: blob:; connect-src 'self'; frame-ancestors 'none'"),
        ),
    ]
}

pub(crate) fn asset(content_type: &'static str, body: &'static str) -> Response {
    (headers(content_type), body).into_response()
}

pub(crate) fn json(status: StatusCode, body: Vec<u8>) -> Response {
    (status, headers("application/json"), body).into_response()
}

pub(crate) fn error(e: &ApiError) -> Response {
    let status = StatusCode::from_u16(e.status).unwrap_or(StatusCode::BAD_REQUEST);
    let body = serde_json::to_vec(e).unwrap_or_else(|_| br#"{"error":"bad request"}"#.to_vec());
    json(status, body)
}
