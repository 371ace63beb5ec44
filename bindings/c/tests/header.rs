//! The committed header `include/trowel.h` is what cbindgen makes of `src/lib.rs` (and the
//! modules it declares, which cbindgen follows) today.
//!
//! The header is committed so that C and C++ users get it without running Cargo and review its
//! changes in diffs; this test is what keeps it from drifting: it regenerates the header and
//! fails on any difference. `TROWEL_BLESS=1 cargo test -p trowel-c --test header` rewrites it.

use std::path::Path;

#[test]
fn committed_header_matches_cbindgen() {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR"));
    let config = cbindgen::Config::from_file(dir.join("cbindgen.toml")).expect("cbindgen.toml");
    let bindings = cbindgen::Builder::new()
        .with_config(config)
        .with_src(dir.join("src/lib.rs"))
        .generate()
        .expect("cbindgen parses src/lib.rs");
    let mut generated = Vec::new();
    bindings.write(&mut generated);
    let path = dir.join("include/trowel.h");
    if std::env::var_os("TROWEL_BLESS").is_some() {
        std::fs::write(&path, &generated).expect("include/trowel.h is writable");
    }
    let committed = std::fs::read(&path).unwrap_or_default();
    assert!(
        committed == generated,
        "include/trowel.h differs from what cbindgen generates from src/lib.rs; \
         run `TROWEL_BLESS=1 cargo test -p trowel-c --test header` and commit the header"
    );
}
