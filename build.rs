//! Links the `gyrolab` executable at a fixed address on Linux (`-no-pie`): the linker then resolves the
//! binary's 45 000 internal pointers once, where a position-independent executable has the dynamic loader
//! relocate them at every start — a millisecond of each `simulate` process, which CI and sweeps start by the
//! thousand. The shared libraries are still placed at random; only the executable's own image is not.

fn main() {
    println!("cargo:rerun-if-changed=build.rs");
    if std::env::var("CARGO_CFG_TARGET_OS").as_deref() == Ok("linux") {
        println!("cargo:rustc-link-arg-bins=-no-pie");
    }
}
