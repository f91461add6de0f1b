//! Small widgets the side panel and the views both show, so that neither imports the
//! other.

/// "Exclude outliers": the robust-statistics setting (method §10.9), wherever it is shown.
pub(crate) fn robust_checkbox_ui(ui: &mut egui::Ui, robust: &mut bool) {
    ui.checkbox(robust, "Exclude outliers").on_hover_text(
        "Measurements beyond 5 x 1.4826 x MAD of their sensor's residuals leave every statistic; the reference's leave its fits",
    );
}
