//! With the `sdp` feature, clarabel's PSD cone calls BLAS and LAPACK: link the system OpenBLAS
//! (Debian: libopenblas-dev), which carries both.
fn main() {
    println!("cargo:rerun-if-changed=build.rs");
    if std::env::var_os("CARGO_FEATURE_SDP").is_some() {
        println!("cargo:rustc-link-lib=openblas");
    }
}
