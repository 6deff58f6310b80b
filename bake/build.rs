// intel_tex_2's ISPC kernels are C++ objects; they need the C++ runtime at link time.
fn main() {
    println!("cargo:rustc-link-lib=dylib=stdc++");
}
