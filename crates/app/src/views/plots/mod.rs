//! The plot views: tracks with fits and windows, residuals, histograms, K-S, plan, one
//! file each, and what they share (axes, sensor colours, the view cache). They draw
//! what the analysis returns (pooled residuals, the K-S gap, histograms, window biases)
//! and compute no statistic of their own.

mod common;
mod histograms;
mod ks;
mod plan;
mod residuals;
mod tracks;

pub(crate) use histograms::*;
pub(crate) use ks::*;
pub(crate) use plan::*;
pub(crate) use residuals::*;
pub(crate) use tracks::*;

pub(crate) use super::common::{SensorColours, focus_sensor_ui, nice_grid, tick_label};
pub(crate) use common::*;
