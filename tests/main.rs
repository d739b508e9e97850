//! ssgi's integration tests, in one binary: each file below is a module
//! (`cargo test --test integration stability::`). One binary links wgpu
//! once, where one per file linked it fourteen times (docs/testing.md).

mod common;

mod adaptive;
mod back_faces;
mod bad_input;
mod bent_normals;
mod estimators;
mod fuzz;
mod generic;
mod gpu_matches_cpu;
mod halton;
mod in_app_resolve;
mod stability;
mod temporal;
mod variant_cache;
mod variants;
