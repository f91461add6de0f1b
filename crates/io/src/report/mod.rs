//! The trial report (the `report` feature): one self-contained HTML file (`html.rs`)
//! with inline SVG plots (its Plots section in `figures.rs`), drawn by `svg.rs`; a
//! sensor's residual plots (`plots.rs`) are also exported as SVG by the workbench.

mod figures;
pub mod html;
pub mod plots;
pub mod svg;
