//! The C allocator's settings for rtrace and rpict: loading a scene allocates and frees
//! its parsed primitives, objects and BVH build buffers in blocks of megabytes, which glibc
//! by default takes from and gives back to the kernel each time (mmap/munmap), so that
//! every page is faulted in afresh. Kept in the heap instead, freed blocks are reused: the
//! suite's instanced inst.oct loads with a quarter fewer page faults (47,000 against
//! 63,000 in 10 runs, scripts/bench-octree-load.sh).

/// Serve blocks below 64 MiB from the heap and keep up to 128 MiB of freed memory there
/// (glibc's M_MMAP_THRESHOLD and M_TRIM_THRESHOLD; the defaults are 128 KiB, growing with
/// use, and 128 KiB). Nothing elsewhere: other allocators manage their memory their own way.
pub fn keep_freed_memory() {
    #[cfg(all(target_os = "linux", target_env = "gnu"))]
    // SAFETY: mallopt only sets two of glibc's allocator parameters; it is called before
    // any thread is started.
    unsafe {
        libc::mallopt(libc::M_MMAP_THRESHOLD, 64 << 20);
        libc::mallopt(libc::M_TRIM_THRESHOLD, 128 << 20);
    }
}
