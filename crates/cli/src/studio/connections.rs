//! The studio's connections: accepted a bounded number at a time, each closed when it
//! sends no request head within [`HEADER_TIMEOUT`] (from its opening, and again after each
//! answer, so an idle keep-alive connection closes too). When every place is taken, the
//! connection that has been idle longest is closed to make room, so a crowd of idle
//! sockets cannot lock the user out: a connection with a request in flight is never the
//! one closed, and when every connection has one the newcomer is closed instead.

use std::collections::VecDeque;
use std::convert::Infallible;
use std::sync::atomic::{AtomicBool, AtomicU64, AtomicUsize, Ordering};
use std::sync::{Arc, Mutex};
use std::time::{Duration, Instant};

use axum::Router;
use hyper::body::Incoming;
use hyper_util::rt::{TokioIo, TokioTimer};
use tokio::sync::Notify;

/// The most connections open at once.
pub const MAX_CONNECTIONS: usize = 256;
/// How long a connection may take to send a request's head, and may stay idle between
/// requests.
pub const HEADER_TIMEOUT: Duration = Duration::from_secs(10);

/// One open connection, as the accept loop sees it.
struct Open {
    /// Requests in flight on it.
    busy: AtomicUsize,
    /// When it last finished or began a request, ms since the studio started.
    active_ms: AtomicU64,
    /// Whether it has closed.
    closed: AtomicBool,
    /// Told to close it.
    close: Notify,
}

/// Accepts connections on `listener` and serves `router` on each until `stop` completes.
pub async fn serve(
    listener: tokio::net::TcpListener,
    router: Router,
    stop: impl std::future::Future<Output = ()>,
) {
    let open: Arc<Mutex<VecDeque<Arc<Open>>>> = Arc::default();
    let started = Instant::now();
    let now = move || started.elapsed().as_millis() as u64;
    tokio::pin!(stop);
    loop {
        let accepted = tokio::select! {
            a = listener.accept() => a,
            () = &mut stop => return,
        };
        let stream = match accepted {
            Ok((stream, _)) => stream,
            // Out of file descriptors or a connection reset before it was taken: wait a
            // moment rather than spin.
            Err(_) => {
                tokio::time::sleep(Duration::from_millis(20)).await;
                continue;
            }
        };
        let conn = Arc::new(Open {
            busy: AtomicUsize::new(0),
            active_ms: AtomicU64::new(now()),
            closed: AtomicBool::new(false),
            close: Notify::new(),
        });
        if !make_room(&open, &conn) {
            continue;
        }
        let router = router.clone();
        let this = conn.clone();
        tokio::spawn(async move {
            let service = hyper::service::service_fn(move |request: hyper::Request<Incoming>| {
                let router = router.clone();
                let conn = this.clone();
                async move {
                    conn.busy.fetch_add(1, Ordering::SeqCst);
                    conn.active_ms.store(now(), Ordering::SeqCst);
                    let answer = tower_service::Service::call(&mut router.clone(), request).await;
                    conn.active_ms.store(now(), Ordering::SeqCst);
                    conn.busy.fetch_sub(1, Ordering::SeqCst);
                    Ok::<_, Infallible>(match answer {
                        Ok(a) => a,
                        Err(never) => match never {},
                    })
                }
            });
            let serving = hyper::server::conn::http1::Builder::new()
                .timer(TokioTimer::new())
                .header_read_timeout(HEADER_TIMEOUT)
                .max_buf_size(64 * 1024)
                .serve_connection(TokioIo::new(stream), service);
            tokio::select! {
                _ = serving => {}
                () = conn.close.notified() => {}
            }
            conn.closed.store(true, Ordering::SeqCst);
        });
    }
}

/// Registers `conn`, first closing the longest-idle connection when all places are taken;
/// `false` (and `conn` not registered) when every one has a request in flight.
fn make_room(open: &Mutex<VecDeque<Arc<Open>>>, conn: &Arc<Open>) -> bool {
    let mut open = open.lock().unwrap_or_else(|p| p.into_inner());
    open.retain(|c| !c.closed.load(Ordering::SeqCst));
    if open.len() >= MAX_CONNECTIONS {
        let idlest = open
            .iter()
            .enumerate()
            .filter(|(_, c)| c.busy.load(Ordering::SeqCst) == 0)
            .min_by_key(|(_, c)| c.active_ms.load(Ordering::SeqCst))
            .map(|(i, _)| i);
        let Some(c) = idlest.and_then(|i| open.remove(i)) else {
            return false;
        };
        c.closed.store(true, Ordering::SeqCst);
        c.close.notify_one();
    }
    open.push_back(conn.clone());
    true
}
