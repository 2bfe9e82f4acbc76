/// The FMU calls its logger as a C variadic function, which Rust cannot define; a
/// tiny C shim formats the message and forwards it to a Rust sink (src/library.rs).
fn main() {
    println!("cargo:rerun-if-changed=src/logger_shim.c");
    cc::Build::new()
        .file("src/logger_shim.c")
        .warnings(true)
        .compile("kafo_master_logger");
}
