//! A counting global allocator: the live bytes, their peak and the largest single request, so
//! that a case can be checked against the readers' allocation limits.
//!
//! A request above [`REFUSE_ABOVE`] is not passed to the system allocator: it is recorded, a
//! line naming the request and the file holding the case's input goes to stderr, and null is
//! returned. Rust then calls `handle_alloc_error`, which aborts the process (a global allocator
//! must not unwind, and turning an allocation failure into a panic needs an unstable flag). The
//! failure is loud and names the input, and the machine never swaps.

use std::alloc::{GlobalAlloc, Layout, System};
use std::io::Write;
use std::sync::atomic::{AtomicPtr, AtomicUsize, Ordering::Relaxed};

/// Requests above this are refused: 4 GiB, eight times the per-case limit the harness asserts,
/// so that a request between the two fails the case cleanly (with its input, shrunk) and only
/// one far past it aborts.
pub const REFUSE_ABOVE: usize = 4 << 30;

/// The counting allocator, installed as the test binary's global allocator.
pub struct Counting;

static LIVE: AtomicUsize = AtomicUsize::new(0);
static PEAK: AtomicUsize = AtomicUsize::new(0);
static LARGEST: AtomicUsize = AtomicUsize::new(0);
/// The file holding the input of the case running: a leaked path, named when a request is
/// refused.
static CASE_FILE: AtomicPtr<String> = AtomicPtr::new(std::ptr::null_mut());

/// What a case allocated beyond what was live when it started (bytes).
#[derive(Clone, Copy, Debug)]
pub struct Usage {
    /// Peak live bytes above the start.
    pub peak: usize,
    /// Largest single request.
    pub largest: usize,
}

/// Names the file whose input the following cases run on, for the refusal message.
pub fn set_case_file(path: &std::path::Path) {
    let leaked = Box::into_raw(Box::new(path.display().to_string()));
    let old = CASE_FILE.swap(leaked, Relaxed);
    if !old.is_null() {
        // SAFETY: every pointer stored came from Box::into_raw above; the allocator only reads
        // it on refusal, which aborts, so no reader outlives this drop. Tests holding the
        // harness's lock are the only writers.
        drop(unsafe { Box::from_raw(old) });
    }
}

/// Runs `f` and returns what it allocated. Only meaningful while no other thread allocates
/// much: the harness runs one target at a time.
pub fn measure<T>(f: impl FnOnce() -> T) -> (T, Usage) {
    let base = LIVE.load(Relaxed);
    PEAK.store(base, Relaxed);
    LARGEST.store(0, Relaxed);
    let out = f();
    let usage = Usage {
        peak: PEAK.load(Relaxed).saturating_sub(base),
        largest: LARGEST.load(Relaxed),
    };
    (out, usage)
}

fn grew(by: usize, request: usize) {
    let live = LIVE.fetch_add(by, Relaxed) + by;
    PEAK.fetch_max(live, Relaxed);
    LARGEST.fetch_max(request, Relaxed);
}

/// `p`, a fresh block of `size` bytes unless null, counted.
fn counted(p: *mut u8, size: usize) -> *mut u8 {
    if !p.is_null() {
        grew(size, size);
    }
    p
}

/// Whether `size` is refused; if so, says so on stderr without allocating.
fn refuse(size: usize) -> bool {
    if size <= REFUSE_ABOVE {
        return false;
    }
    LARGEST.fetch_max(size, Relaxed);
    let mut digits = [0u8; 20];
    let mut n = size;
    let mut at = digits.len();
    loop {
        at -= 1;
        digits[at] = b'0' + (n % 10) as u8;
        n /= 10;
        if n == 0 {
            break;
        }
    }
    let mut err = std::io::stderr();
    let _ = err.write_all(b"\nfuzz: refused an allocation of ");
    let _ = err.write_all(&digits[at..]);
    let _ = err.write_all(b" bytes (more than 4 GiB); the input is in ");
    let file = CASE_FILE.load(Relaxed);
    if !file.is_null() {
        // SAFETY: see set_case_file; the string is not freed while a case runs.
        let _ = err.write_all(unsafe { (*file).as_bytes() });
    }
    let _ = err.write_all(b"\n");
    true
}

// SAFETY: every call is passed to `System` unchanged (or refused with null, which the
// GlobalAlloc contract allows); the counters are atomics and never allocate.
unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        if refuse(layout.size()) {
            return std::ptr::null_mut();
        }
        // SAFETY: the caller's layout, passed on.
        counted(unsafe { System.alloc(layout) }, layout.size())
    }

    unsafe fn alloc_zeroed(&self, layout: Layout) -> *mut u8 {
        if refuse(layout.size()) {
            return std::ptr::null_mut();
        }
        // SAFETY: as in alloc.
        counted(unsafe { System.alloc_zeroed(layout) }, layout.size())
    }

    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        // SAFETY: the caller's pointer and layout, passed on.
        unsafe { System.dealloc(ptr, layout) };
        LIVE.fetch_sub(layout.size(), Relaxed);
    }

    unsafe fn realloc(&self, ptr: *mut u8, layout: Layout, new_size: usize) -> *mut u8 {
        if refuse(new_size) {
            return std::ptr::null_mut();
        }
        // SAFETY: the caller's arguments, passed on.
        let p = unsafe { System.realloc(ptr, layout, new_size) };
        if !p.is_null() {
            let old = layout.size();
            if new_size >= old {
                grew(new_size - old, new_size);
            } else {
                LIVE.fetch_sub(old - new_size, Relaxed);
            }
        }
        p
    }
}
