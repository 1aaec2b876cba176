//! A buffer mapping as a future, for the browser: there nothing may block, so the page awaits
//! the callback wgpu runs when the browser has mapped the buffer (natively the context blocks on
//! `device.poll` instead and never needs this).

use std::cell::RefCell;
use std::future::Future;
use std::pin::Pin;
use std::rc::Rc;
use std::task::{Context, Poll, Waker};

type MapResult = Result<(), wgpu::BufferAsyncError>;

/// Shared by the waiting code and the callback; single-threaded, like the browser's main thread.
#[derive(Clone, Default)]
pub struct Mapping(Rc<RefCell<State>>);

#[derive(Default)]
struct State {
    result: Option<MapResult>,
    waker: Option<Waker>,
}

impl Mapping {
    /// Called from the mapping's callback: stores the result and wakes the waiting task.
    pub fn finish(&self, result: MapResult) {
        let mut state = self.0.borrow_mut();
        state.result = Some(result);
        if let Some(waker) = state.waker.take() {
            waker.wake();
        }
    }
}

impl Future for Mapping {
    type Output = MapResult;

    fn poll(self: Pin<&mut Self>, cx: &mut Context<'_>) -> Poll<MapResult> {
        let mut state = self.0.borrow_mut();
        match state.result.take() {
            Some(result) => Poll::Ready(result),
            None => {
                state.waker = Some(cx.waker().clone());
                Poll::Pending
            }
        }
    }
}
