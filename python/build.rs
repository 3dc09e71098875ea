//! The extension finds MuJoCo's library next to it once installed: the `mujoco==3.17.0`
//! wheel (a dependency of this one) puts `libmujoco.so.3.17.0` in `site-packages/mujoco/`,
//! and the extension lives in `site-packages/quadlab/`. That relative path is its only
//! search path: a published wheel must not name a folder of the machine that built it.

fn main() {
    println!("cargo::rerun-if-changed=build.rs");
    println!("cargo::rustc-link-arg=-Wl,-rpath,$ORIGIN/../mujoco");
}
