//! The extension finds MuJoCo's library next to it once installed: the `mujoco==3.17.0`
//! wheel (a dependency of this one) puts `libmujoco.so.3.17.0` in `site-packages/mujoco/`,
//! and the extension lives in `site-packages/quadlab/`. In the checkout, the library that
//! `scripts/fetch-mujoco.sh` unpacked is found as well.

fn main() {
    println!("cargo::rerun-if-env-changed=MUJOCO_DYNAMIC_LINK_DIR");
    println!("cargo::rerun-if-changed=build.rs");
    println!("cargo::rustc-link-arg=-Wl,-rpath,$ORIGIN/../mujoco");
    if let Ok(dir) = std::env::var("MUJOCO_DYNAMIC_LINK_DIR") {
        println!("cargo::rustc-link-arg=-Wl,-rpath,{dir}");
    }
}
