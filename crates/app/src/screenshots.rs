//! PNG screenshots of the window or of the current view. The frame is asked for the
//! image, the image is cut to the view on the UI thread (a copy of its pixels), and the
//! PNG is encoded and written on a thread: encoding a full window takes longer than a
//! frame.

use std::path::{Path, PathBuf};
use std::sync::Arc;
use std::sync::mpsc::{Receiver, TryRecvError};

use image::ImageEncoder as _;

use crate::action::ShotKind;
use crate::job::Job;
use crate::workbench::Workbench;
use boresight_io::output::write_atomically;

/// A screenshot from its request to its file.
#[derive(Default)]
pub(crate) struct Screenshots {
    /// Asked for; the next frame requests the image.
    requested: Option<(PathBuf, ShotKind)>,
    /// Requested from the frame; the image arrives on the receiver.
    awaiting_image: Option<(Receiver<Arc<egui::ColorImage>>, PathBuf, ShotKind)>,
    /// Being encoded and written.
    writing: Option<Job<PathBuf, std::io::Result<()>>>,
}

impl Screenshots {
    /// Takes a screenshot of `kind` into `path` at the next frame.
    pub fn take(&mut self, path: PathBuf, kind: ShotKind) {
        self.requested = Some((path, kind));
    }

    pub fn busy(&self) -> bool {
        self.requested.is_some() || self.awaiting_image.is_some() || self.writing.is_some()
    }
}

impl Workbench {
    /// Moves a screenshot one step on: asks the frame for the image, hands the image
    /// to a writer, says how the writing went.
    pub(crate) fn handle_screenshots(&mut self, ctx: &egui::Context) {
        if let Some((path, kind)) = self.shots.requested.take() {
            let (sender, receiver) = std::sync::mpsc::channel();
            ctx.request_screenshot(move |image| {
                let _ = sender.send(image);
            });
            self.shots.awaiting_image = Some((receiver, path, kind));
        }
        self.collect_screenshot_image(ctx);
        if let Some((path, result)) = Job::take_ended(&mut self.shots.writing) {
            match result {
                Some(Ok(())) => self.notify(format!("Wrote {}", path.display()), false),
                Some(Err(e)) => self.notify(format!("Could not write {}: {e}", path.display()), true),
                None => self.notify(
                    format!("Could not write {}: the writer stopped", path.display()),
                    true,
                ),
            }
        }
    }

    fn collect_screenshot_image(&mut self, ctx: &egui::Context) {
        let Some((receiver, path, kind)) = self.shots.awaiting_image.take() else {
            return;
        };
        let image = match receiver.try_recv() {
            Ok(image) => image,
            Err(TryRecvError::Empty) => {
                self.shots.awaiting_image = Some((receiver, path, kind));
                ctx.request_repaint();
                return;
            }
            Err(TryRecvError::Disconnected) => {
                self.notify("The screenshot could not be taken here.", true);
                return;
            }
        };
        let image = match (kind, self.views.view_rect) {
            (ShotKind::Plot, Some(rect)) => Arc::new(image.region(&rect, Some(ctx.pixels_per_point()))),
            _ => image,
        };
        let job_path = path.clone();
        self.shots.writing = Some(Job::start(path, false, Some(ctx), move || {
            save_png(&job_path, &image)
        }));
    }
}

fn save_png(path: &Path, image: &egui::ColorImage) -> std::io::Result<()> {
    let [width, height] = image.size;
    let rgba: Vec<u8> = image.pixels.iter().flat_map(egui::Color32::to_array).collect();
    let mut encoded = Vec::new();
    image::codecs::png::PngEncoder::new(&mut encoded)
        .write_image(
            &rgba,
            width as u32,
            height as u32,
            image::ExtendedColorType::Rgba8,
        )
        .map_err(std::io::Error::other)?;
    write_atomically(path, |out| out.write_all(&encoded))
}
