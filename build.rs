//! Adds an rpath to MuJoCo's library folder so binaries, tests and benches run without
//! `LD_LIBRARY_PATH`. The folder comes from `MUJOCO_DYNAMIC_LINK_DIR`, which
//! `.cargo/config.toml` points at `.mujoco/lib` (filled by `scripts/fetch-mujoco.sh`).

fn main() {
    println!("cargo::rerun-if-env-changed=MUJOCO_DYNAMIC_LINK_DIR");
    println!("cargo::rerun-if-changed=build.rs");
    match std::env::var("MUJOCO_DYNAMIC_LINK_DIR") {
        Ok(dir) => {
            let lib = std::path::Path::new(&dir).join("libmujoco.so");
            if !lib.exists() {
                println!(
                    "cargo::error=MuJoCo 3.17.0 not found in {dir}: run `make mujoco` (scripts/fetch-mujoco.sh) or point MUJOCO_DYNAMIC_LINK_DIR at a folder holding libmujoco.so"
                );
                return;
            }
            println!("cargo::rustc-link-arg=-Wl,-rpath,{dir}");
        }
        Err(_) => println!(
            "cargo::warning=MUJOCO_DYNAMIC_LINK_DIR is not set; the binary needs MuJoCo on the loader path"
        ),
    }
}
