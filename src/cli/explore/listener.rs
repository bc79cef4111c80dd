//! The explorer's listener: connections whose errors are answered as the API answers them.
//!
//! The HTTP layer (hyper) refuses some requests before any handler sees them: a request
//! line or headers too long (414, 431), a request it cannot parse (400). It answers them
//! with an empty body and closes the connection. Every other answer of the explorer is a
//! JSON `{"error": ...}`; so that a client never has to tell the two apart, each
//! connection's writes are watched, and such a body-less error head is replaced by the
//! same status with its JSON error (the connection closes after it either way).
//!
//! The HTTP layer also accepts a request with both `Content-Length` and
//! `Transfer-Encoding` (the latter wins, RFC 9112, 6.3) and drops the former before any
//! handler sees it; RFC 9112 lets a server refuse such a request, as a sign of request
//! smuggling, and the explorer does: each request's head is read here as it arrives, and
//! one with both is answered 400 and the connection closed, before the HTTP layer reads it.

use std::io;
use std::pin::Pin;
use std::task::{Context, Poll};

use tokio::io::{AsyncRead, AsyncWrite, ReadBuf};
use tokio::net::{TcpListener, TcpStream};

/// A TCP listener whose connections answer the HTTP layer's own errors in JSON.
pub struct JsonErrorListener(pub TcpListener);

impl axum::serve::Listener for JsonErrorListener {
    type Io = JsonErrors<TcpStream>;
    type Addr = std::net::SocketAddr;

    async fn accept(&mut self) -> (Self::Io, Self::Addr) {
        let (io, addr) = axum::serve::Listener::accept(&mut self.0).await;
        (JsonErrors::new(io), addr)
    }

    fn local_addr(&self) -> io::Result<Self::Addr> {
        self.0.local_addr()
    }
}

/// A connection whose body-less error heads are written with a JSON body instead, and
/// whose requests with both `Content-Length` and `Transfer-Encoding` are refused.
pub struct JsonErrors<S> {
    inner: S,
    /// A replacement being written: its bytes, how many are out, and the length of the
    /// write it stands for.
    pending: Option<(Vec<u8>, usize, usize)>,
    /// The head of the request arriving (until its blank line), when one is awaited: at
    /// the start and after each answer.
    head: Option<Vec<u8>>,
    /// A refusal being written (its bytes and how many are out); the connection ends
    /// after it.
    refusal: Option<(Vec<u8>, usize)>,
}

/// The most of a request head watched for its framing headers (the HTTP layer refuses
/// longer heads itself).
const MAX_HEAD_WATCHED: usize = 1 << 20;

impl<S> JsonErrors<S> {
    /// Wraps a connection.
    pub fn new(inner: S) -> Self {
        JsonErrors {
            inner,
            pending: None,
            head: Some(Vec::new()),
            refusal: None,
        }
    }
}

/// Whether a request head (up to its blank line) frames its body twice: both
/// `Content-Length` and `Transfer-Encoding`.
pub fn framed_twice(head: &[u8]) -> bool {
    let text = String::from_utf8_lossy(head).to_ascii_lowercase();
    let has = |name: &str| text.split("\r\n").skip(1).any(|l| l.starts_with(name));
    has("content-length:") && has("transfer-encoding:")
}

fn refusal_bytes() -> Vec<u8> {
    let body = serde_json::json!({
        "error": "the request has both Content-Length and Transfer-Encoding: give one (RFC 9112, 6.1)"
    })
    .to_string();
    format!(
        "HTTP/1.1 400 Bad Request\r\ncontent-type: application/json\r\nconnection: close\r\ncontent-length: {}\r\n\r\n{body}",
        body.len()
    )
    .into_bytes()
}

/// The JSON answer for a head the HTTP layer wrote itself: `HTTP/1.1 4xx ...` with no body
/// (`content-length: 0`), which no handler of the explorer writes.
pub fn replacement(head: &[u8]) -> Option<Vec<u8>> {
    let text = std::str::from_utf8(head).ok()?;
    let rest = text.strip_prefix("HTTP/1.1 ")?;
    let end = text.find("\r\n\r\n")?;
    if end + 4 != text.len() {
        return None;
    }
    let lower = text.to_ascii_lowercase();
    if !lower.contains("\r\ncontent-length: 0\r\n") {
        return None;
    }
    let status_line = rest.split("\r\n").next()?;
    let (code, reason) = status_line.split_once(' ')?;
    let message = match code {
        "414" => {
            "the request line is too long (the query is longer than the 64 kB the server reads)"
        }
        "431" => "the request's headers are too large",
        "400" => "the request is not valid HTTP/1.1",
        "408" => "the request did not arrive in time",
        "413" => "the request is too large",
        _ if code.starts_with('4') || code.starts_with('5') => reason,
        _ => return None,
    };
    let body = serde_json::json!({ "error": message }).to_string();
    Some(
        format!(
            "HTTP/1.1 {code} {reason}\r\ncontent-type: application/json\r\nconnection: close\r\ncontent-length: {}\r\n\r\n{body}",
            body.len()
        )
        .into_bytes(),
    )
}

impl<S: AsyncRead + AsyncWrite + Unpin> AsyncRead for JsonErrors<S> {
    fn poll_read(
        mut self: Pin<&mut Self>,
        cx: &mut Context<'_>,
        buf: &mut ReadBuf<'_>,
    ) -> Poll<io::Result<()>> {
        let this = &mut *self;
        // A refusal under way: written whole, then the end of the connection for the HTTP
        // layer (it has seen no part of the request).
        if let Some((bytes, out)) = this.refusal.as_mut() {
            while *out < bytes.len() {
                match Pin::new(&mut this.inner).poll_write(cx, &bytes[*out..]) {
                    Poll::Ready(Ok(0)) => return Poll::Ready(Ok(())),
                    Poll::Ready(Ok(n)) => *out += n,
                    Poll::Ready(Err(_)) => return Poll::Ready(Ok(())),
                    Poll::Pending => return Poll::Pending,
                }
            }
            let _ = Pin::new(&mut this.inner).poll_flush(cx);
            return Poll::Ready(Ok(()));
        }
        let before = buf.filled().len();
        match Pin::new(&mut this.inner).poll_read(cx, buf) {
            Poll::Ready(Ok(())) => {}
            other => return other,
        }
        if let Some(head) = this.head.as_mut() {
            head.extend_from_slice(&buf.filled()[before..]);
            if let Some(end) = head.windows(4).position(|w| w == b"\r\n\r\n") {
                if framed_twice(&head[..end]) {
                    buf.set_filled(before);
                    this.head = None;
                    this.refusal = Some((refusal_bytes(), 0));
                    cx.waker().wake_by_ref();
                    return Poll::Pending;
                }
                this.head = None;
            } else if head.len() > MAX_HEAD_WATCHED {
                this.head = None;
            }
        }
        Poll::Ready(Ok(()))
    }
}

impl<S: AsyncWrite + Unpin> AsyncWrite for JsonErrors<S> {
    fn poll_write(
        mut self: Pin<&mut Self>,
        cx: &mut Context<'_>,
        buf: &[u8],
    ) -> Poll<io::Result<usize>> {
        let this = &mut *self;
        // An answer starts: the next request's head is watched.
        if this.pending.is_none() && buf.starts_with(b"HTTP/1.1 ") {
            this.head = Some(Vec::new());
        }
        if this.pending.is_none()
            && let Some(bytes) = replacement(buf)
        {
            this.pending = Some((bytes, 0, buf.len()));
        }
        if let Some((bytes, out, stands_for)) = this.pending.as_mut() {
            while *out < bytes.len() {
                match Pin::new(&mut this.inner).poll_write(cx, &bytes[*out..]) {
                    Poll::Ready(Ok(0)) => {
                        return Poll::Ready(Err(io::ErrorKind::WriteZero.into()));
                    }
                    Poll::Ready(Ok(n)) => *out += n,
                    Poll::Ready(Err(e)) => return Poll::Ready(Err(e)),
                    Poll::Pending => return Poll::Pending,
                }
            }
            let n = *stands_for;
            this.pending = None;
            return Poll::Ready(Ok(n));
        }
        Pin::new(&mut this.inner).poll_write(cx, buf)
    }

    fn poll_flush(mut self: Pin<&mut Self>, cx: &mut Context<'_>) -> Poll<io::Result<()>> {
        Pin::new(&mut self.inner).poll_flush(cx)
    }

    fn poll_shutdown(mut self: Pin<&mut Self>, cx: &mut Context<'_>) -> Poll<io::Result<()>> {
        Pin::new(&mut self.inner).poll_shutdown(cx)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn only_body_less_error_heads_are_replaced() {
        let head = b"HTTP/1.1 414 URI Too Long\r\nconnection: close\r\ncontent-length: 0\r\ndate: x\r\n\r\n";
        let r = String::from_utf8(replacement(head).unwrap()).unwrap();
        assert!(r.starts_with("HTTP/1.1 414 URI Too Long\r\n"));
        let body = &r[r.find("\r\n\r\n").unwrap() + 4..];
        let v: serde_json::Value = serde_json::from_str(body).unwrap();
        assert!(v["error"].as_str().unwrap().contains("too long"));
        // A handler's answer (a body, or a success) is left alone.
        assert!(replacement(b"HTTP/1.1 200 OK\r\ncontent-length: 0\r\n\r\n").is_none());
        assert!(
            replacement(b"HTTP/1.1 400 Bad Request\r\ncontent-length: 12\r\n\r\n{\"error\":1}")
                .is_none()
        );
    }

    #[test]
    fn a_head_with_both_framings_is_told() {
        assert!(framed_twice(
            b"POST /x HTTP/1.1\r\nHost: a\r\nContent-Length: 5\r\nTransfer-Encoding: chunked"
        ));
        assert!(!framed_twice(
            b"POST /x HTTP/1.1\r\nHost: a\r\nContent-Length: 5"
        ));
        // A header's value naming the other is not the other header.
        assert!(!framed_twice(
            b"GET /x?content-length:1 HTTP/1.1\r\nX-Transfer-Encoding: y"
        ));
    }
}
