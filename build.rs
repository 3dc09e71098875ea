//! Digests the sources a run's behaviour depends on (`QUADLAB_SOURCE_DIGEST`, stored in
//! every run record), and adds an rpath to MuJoCo's library folder so binaries, tests and
//! benches run without `LD_LIBRARY_PATH`. The folder comes from `MUJOCO_DYNAMIC_LINK_DIR`, which
//! `.cargo/config.toml` points at `.mujoco/lib` (filled by `scripts/fetch-mujoco.sh`).

#[path = "src/fnv.rs"]
mod fnv;

fn main() {
    println!("cargo::rerun-if-env-changed=MUJOCO_DYNAMIC_LINK_DIR");
    println!("cargo::rerun-if-changed=build.rs");
    source_digest();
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

/// A 64-bit FNV-1a digest of every file under `src/` and `mjcf/` and of `Cargo.lock`
/// (paths and contents, in sorted order): two builds with the same digest run the same
/// code on the same robot. Records carry it so a resumed study can say which of its cases
/// an earlier build ran.
fn source_digest() {
    let root =
        std::path::PathBuf::from(std::env::var("CARGO_MANIFEST_DIR").expect("cargo sets it"));
    let mut files = vec![root.join("Cargo.lock")];
    for dir in ["src", "mjcf"] {
        println!("cargo::rerun-if-changed={dir}");
        collect(&root.join(dir), &mut files);
    }
    println!("cargo::rerun-if-changed=Cargo.lock");
    files.sort();
    let mut h = fnv::START;
    for file in &files {
        let name = file
            .strip_prefix(&root)
            .unwrap_or(file)
            .to_string_lossy()
            .into_owned();
        h = fnv::extend(h, name.as_bytes());
        h = fnv::extend(h, &[0]);
        h = fnv::extend(h, &std::fs::read(file).unwrap_or_default());
    }
    println!("cargo::rustc-env=QUADLAB_SOURCE_DIGEST={}", fnv::text(h));
}

fn collect(dir: &std::path::Path, files: &mut Vec<std::path::PathBuf>) {
    let Ok(entries) = std::fs::read_dir(dir) else {
        return;
    };
    for entry in entries.flatten() {
        let path = entry.path();
        if path.is_dir() {
            collect(&path, files);
        } else {
            files.push(path);
        }
    }
}
