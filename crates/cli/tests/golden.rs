//! The README's main-job table is what the main job prints: `trowel campaign` on the built-in
//! defaults, seed 1, at the process boundary. When a change moves a number, this fails with the
//! new table; update the README block (between the `main-job` markers) and say why in the commit.
//! A snapshot of trowel's own output: it keeps the README in step with the code and is not
//! evidence that the numbers are right.

use std::process::Command;

fn readme_block() -> String {
    let readme = std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/../../README.md"))
        .expect("README.md");
    let start = readme
        .find("<!-- main-job:begin -->")
        .expect("README has a main-job:begin marker");
    let end = readme
        .find("<!-- main-job:end -->")
        .expect("README has a main-job:end marker");
    let block = &readme[start..end];
    let open = block.find("```\n").expect("a fenced block") + 4;
    let close = block.rfind("```").expect("a closing fence");
    block[open..close].to_string()
}

#[test]
fn the_readme_table_is_the_main_jobs_output() {
    let out = Command::new(env!("CARGO_BIN_EXE_trowel"))
        .arg("campaign")
        .output()
        .expect("the binary runs");
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let printed = String::from_utf8(out.stdout).expect("UTF-8");
    assert_eq!(
        readme_block(),
        printed,
        "\nThe main job now prints:\n{printed}\nUpdate the README's main-job block to it."
    );
}
