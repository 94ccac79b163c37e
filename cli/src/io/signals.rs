//! SIGINT and SIGTERM while an output is being written: the handler removes the output's
//! temporary file (`unlink` is async-signal-safe) and then lets the signal end the process as
//! it would have. Stale temporaries of a killed process (SIGKILL, power loss) are swept by the
//! next write of the same target ([`super::atomic`]).

use std::path::Path;

#[cfg(unix)]
mod imp {
    use std::ffi::CString;
    use std::sync::atomic::{AtomicPtr, Ordering};

    /// Temporary files being written now (a few: writes are sequential).
    static SLOTS: [AtomicPtr<libc::c_char>; 4] =
        [const { AtomicPtr::new(std::ptr::null_mut()) }; 4];

    extern "C" fn on_signal(sig: libc::c_int) {
        for slot in &SLOTS {
            let p = slot.swap(std::ptr::null_mut(), Ordering::SeqCst);
            if !p.is_null() {
                // SAFETY: `p` came from CString::into_raw and is a valid C string.
                unsafe { libc::unlink(p) };
            }
        }
        // SAFETY: restoring the default action and re-raising are async-signal-safe.
        unsafe {
            libc::signal(sig, libc::SIG_DFL);
            libc::raise(sig);
        }
    }

    pub fn install() {
        let handler = on_signal as extern "C" fn(libc::c_int) as libc::sighandler_t;
        // SAFETY: the handler only does async-signal-safe work.
        unsafe {
            libc::signal(libc::SIGINT, handler);
            libc::signal(libc::SIGTERM, handler);
        }
    }

    pub fn track(path: &std::path::Path) -> Option<usize> {
        use std::os::unix::ffi::OsStrExt;
        let c = CString::new(path.as_os_str().as_bytes()).ok()?.into_raw();
        for (i, slot) in SLOTS.iter().enumerate() {
            if slot
                .compare_exchange(std::ptr::null_mut(), c, Ordering::SeqCst, Ordering::SeqCst)
                .is_ok()
            {
                return Some(i);
            }
        }
        // SAFETY: `c` is ours and was not stored.
        drop(unsafe { CString::from_raw(c) });
        None
    }

    pub fn untrack(i: usize) {
        let p = SLOTS[i].swap(std::ptr::null_mut(), Ordering::SeqCst);
        if !p.is_null() {
            // SAFETY: `p` came from CString::into_raw.
            drop(unsafe { CString::from_raw(p) });
        }
    }
}

/// Install the handlers (the binary does, once, before running a command).
pub fn install() {
    #[cfg(unix)]
    imp::install();
}

/// While alive, a signal removes `path` before the process ends.
pub struct Tracked(#[allow(dead_code)] Option<usize>);

/// Track the temporary file `path` until the returned guard is dropped.
pub fn track(path: &Path) -> Tracked {
    #[cfg(unix)]
    return Tracked(imp::track(path));
    #[cfg(not(unix))]
    {
        let _ = path;
        Tracked(None)
    }
}

impl Drop for Tracked {
    fn drop(&mut self) {
        #[cfg(unix)]
        if let Some(i) = self.0 {
            imp::untrack(i);
        }
    }
}
