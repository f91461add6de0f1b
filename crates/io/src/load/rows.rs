//! The loader's rows before they become a trial (method §1): each with where it came
//! from, gathered per series in chunks.

use boresight_core::trial::Sample;

/// Where a loaded value came from, for duplicate errors that name both places, and the
/// row's `time_utc` in nanoseconds since 1970 (method §11.1), kept exact until the epoch
/// is known; 0 for other time formats, whose value is in the row's own `time_s`.
#[derive(Debug, Clone, Copy)]
pub(super) struct Origin {
    pub file: usize,
    pub place: Place,
    pub utc_ns: i64,
}

/// Where in its file a row is.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord)]
pub(super) enum Place {
    /// A text file's line and 1-based column.
    Text { line: u64, column: u32 },
    /// The byte offset of a record in a binary file (method §13), which has no lines.
    Byte(u64),
}

impl Origin {
    pub fn text(file: usize, line: u64, column: usize, utc_ns: i64) -> Self {
        Origin {
            file,
            place: Place::Text {
                line,
                column: u32::try_from(column).unwrap_or(u32::MAX),
            },
            utc_ns,
        }
    }

    pub fn byte(file: usize, offset: u64, utc_ns: i64) -> Self {
        Origin {
            file,
            place: Place::Byte(offset),
            utc_ns,
        }
    }

    fn kind(&self) -> PlaceKind {
        match self.place {
            Place::Text { column, .. } => PlaceKind::Line { column },
            Place::Byte(_) => PlaceKind::Byte,
        }
    }
}

/// What a run's rows have in common about their places: one file, and (for text) the
/// column of their time, so each row keeps only its line or offset.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum PlaceKind {
    Line { column: u32 },
    Byte,
}

/// Rows of one series read one after another from one file: samples and where each
/// came from, column by column. An [`Origin`] per row was 32 bytes beside a 40-byte
/// sample while a trial loaded; a place is 8 (and the UTC time 8 more, only in files
/// with UTC times).
#[derive(Debug)]
pub(super) struct Run {
    file: usize,
    kind: PlaceKind,
    samples: Vec<Sample>,
    /// Each row's line (text) or byte offset (binary).
    places: Vec<u64>,
    /// Each row's `Origin::utc_ns`; empty while every row so far had 0.
    utc_ns: Vec<i64>,
}

impl Run {
    /// A run of one row.
    pub fn starting(sample: Sample, origin: Origin) -> Self {
        let mut run = Run {
            file: origin.file,
            kind: origin.kind(),
            samples: Vec::new(),
            places: Vec::new(),
            utc_ns: Vec::new(),
        };
        run.push(sample, origin);
        run
    }

    fn accepts(&self, origin: &Origin) -> bool {
        self.from(origin.file, origin.kind())
    }

    /// Its rows come from `file` and say where they are the `kind` way.
    fn from(&self, file: usize, kind: PlaceKind) -> bool {
        self.file == file && self.kind == kind
    }

    /// Another row of the run's file (the caller checks [`Run::accepts`]).
    pub fn push(&mut self, sample: Sample, origin: Origin) {
        debug_assert!(self.accepts(&origin), "a run holds rows of one file and kind");
        self.samples.push(sample);
        self.places.push(match origin.place {
            Place::Text { line, .. } => line,
            Place::Byte(offset) => offset,
        });
        if origin.utc_ns != 0 || !self.utc_ns.is_empty() {
            self.utc_ns.resize(self.samples.len() - 1, 0);
            self.utc_ns.push(origin.utc_ns);
        }
    }

    fn len(&self) -> usize {
        self.samples.len()
    }

    fn origin(&self, i: usize) -> Origin {
        let utc_ns = self.utc_ns.get(i).copied().unwrap_or(0);
        match self.kind {
            PlaceKind::Line { column } => Origin {
                file: self.file,
                place: Place::Text {
                    line: self.places[i],
                    column,
                },
                utc_ns,
            },
            PlaceKind::Byte => Origin::byte(self.file, self.places[i], utc_ns),
        }
    }

    /// The rows of `later` (of the same file and kind) after these.
    fn append(&mut self, later: &mut Run) {
        if !later.utc_ns.is_empty() || !self.utc_ns.is_empty() {
            self.utc_ns.resize(self.len(), 0);
            later.utc_ns.resize(later.len(), 0);
            self.utc_ns.append(&mut later.utc_ns);
        }
        self.samples.append(&mut later.samples);
        self.places.append(&mut later.places);
    }

    fn iter(&self) -> impl Iterator<Item = (&Sample, Origin)> {
        self.samples.iter().enumerate().map(|(i, s)| (s, self.origin(i)))
    }
}

/// One series' rows as loaded, in load order, in runs (a file's part, an ASTERIX
/// file's rows): merging parts and files moves runs and never copies rows, and the
/// rows become samples one run at a time.
#[derive(Debug, Default)]
pub(super) struct Rows {
    chunks: Vec<Run>,
}

/// Runs shorter than this are copied onto the last run (of the same file) rather than
/// kept as runs of their own, so rows of interleaved series cost no allocation each.
const SMALLEST_CHUNK: usize = 4096;

impl Rows {
    pub fn len(&self) -> usize {
        self.chunks.iter().map(Run::len).sum()
    }

    pub fn first(&self) -> Option<(&Sample, Origin)> {
        self.chunks.iter().find_map(|c| c.iter().next())
    }

    pub fn iter(&self) -> impl Iterator<Item = (&Sample, Origin)> {
        self.chunks.iter().flat_map(Run::iter)
    }

    /// Calls `f` on every sample with its origin, in load order.
    pub fn each_mut(&mut self, mut f: impl FnMut(&mut Sample, &Origin)) {
        for chunk in &mut self.chunks {
            for i in 0..chunk.len() {
                let origin = chunk.origin(i);
                f(&mut chunk.samples[i], &origin);
            }
        }
    }

    pub fn push(&mut self, sample: Sample, origin: Origin) {
        match self.chunks.last_mut() {
            Some(last) if last.accepts(&origin) => last.push(sample, origin),
            _ => self.chunks.push(Run::starting(sample, origin)),
        }
    }

    /// A run of rows read one after another.
    pub fn push_run(&mut self, mut run: Run) {
        match self.chunks.last_mut() {
            Some(last) if run.len() < SMALLEST_CHUNK && last.from(run.file, run.kind) => {
                last.append(&mut run);
            }
            _ if run.len() == 0 => {}
            _ => self.chunks.push(run),
        }
    }

    /// The rows of `later` after these.
    pub fn append(&mut self, later: Rows) {
        self.chunks.extend(later.chunks);
    }

    /// The samples sorted by time. Two rows at one time are an error naming both (the
    /// earlier in load order first); the rows come back then, for the error's sake.
    pub fn into_sorted(self) -> Result<Vec<Sample>, (Origin, Origin, f64)> {
        let increasing = {
            let mut times = self
                .chunks
                .iter()
                .flat_map(|c| c.samples.iter().map(|s| s.time_s));
            times.next().is_none_or(|first| {
                times
                    .try_fold(first, |previous, t| (previous < t).then_some(t))
                    .is_some()
            })
        };
        if increasing {
            // Recorded in order, as most files are: no sort, one run at a time.
            let mut samples = Vec::with_capacity(self.len());
            for chunk in self.chunks {
                samples.extend_from_slice(&chunk.samples);
            }
            return Ok(samples);
        }
        let mut rows: Vec<(Sample, Origin)> = Vec::with_capacity(self.len());
        rows.extend(self.iter().map(|(s, o)| (*s, o)));
        drop(self);
        // Stable sort: equal times stay in load order, so the error names the later one.
        rows.sort_by(|a, b| a.0.time_s.total_cmp(&b.0.time_s));
        if let Some(pair) = rows.windows(2).find(|p| p[0].0.time_s == p[1].0.time_s) {
            return Err((pair[0].1, pair[1].1, pair[1].0.time_s));
        }
        let mut samples = Vec::with_capacity(rows.len());
        samples.extend(rows.iter().map(|(s, _)| *s));
        Ok(samples)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn row(time_s: f64, line: u64) -> (Sample, Origin) {
        let sample = Sample {
            time_s,
            range_m: 1.0,
            azimuth_rad: 0.0,
            elevation_rad: 0.0,
            range_rate_mps: f64::NAN,
        };
        (sample, Origin::text(0, line, 1, 0))
    }

    fn run(rows: Vec<(Sample, Origin)>) -> Run {
        let mut rows = rows.into_iter();
        let (sample, origin) = rows.next().unwrap();
        let mut run = Run::starting(sample, origin);
        for (sample, origin) in rows {
            run.push(sample, origin);
        }
        run
    }

    fn times(samples: &[Sample]) -> Vec<f64> {
        samples.iter().map(|s| s.time_s).collect()
    }

    #[test]
    fn chunks_in_order_become_samples_in_order_and_others_are_sorted() {
        let mut rows = Rows::default();
        rows.push_run(run(vec![row(1.0, 2), row(2.0, 3)]));
        let mut later = Rows::default();
        later.push_run(run((0..SMALLEST_CHUNK)
            .map(|i| row(3.0 + i as f64, 10 + i as u64))
            .collect()));
        rows.append(later);
        let (sample, origin) = row(1e6, 99);
        rows.push(sample, origin);
        assert_eq!(rows.len(), SMALLEST_CHUNK + 3);
        let samples = rows.into_sorted().unwrap();
        assert_eq!(samples.len(), SMALLEST_CHUNK + 3);
        assert!(samples.windows(2).all(|p| p[0].time_s < p[1].time_s));

        let mut rows = Rows::default();
        rows.push_run(run(vec![row(5.0, 2), row(1.0, 3)]));
        rows.push_run(run(vec![row(3.0, 4)]));
        assert_eq!(times(&rows.into_sorted().unwrap()), vec![1.0, 3.0, 5.0]);
    }

    #[test]
    fn a_repeated_time_names_the_earlier_row_first() {
        let line = |o: Origin| match o.place {
            Place::Text { line, .. } => line,
            Place::Byte(_) => 0,
        };
        let mut rows = Rows::default();
        rows.push_run(run(vec![row(2.0, 7), row(1.0, 8)]));
        rows.push_run(run(vec![row(2.0, 9)]));
        let (first, second, time_s) = rows.into_sorted().unwrap_err();
        assert_eq!((line(first), line(second), time_s), (7, 9, 2.0));
        // In order but for one repeat: not mistaken for increasing.
        let mut rows = Rows::default();
        rows.push_run(run(vec![row(1.0, 2), row(1.0, 3), row(4.0, 4)]));
        assert!(rows.into_sorted().is_err());
    }

    #[test]
    fn each_row_keeps_its_own_place_and_utc_time_across_runs_and_files() {
        let (sample, _) = row(1.0, 0);
        let mut rows = Rows::default();
        // A run without UTC times, then rows of the same file with them (appended onto
        // it), an ASTERIX file's rows and a single row of another text file.
        rows.push_run(run(vec![row(1.0, 5), row(2.0, 6)]));
        rows.push_run(run(vec![
            (sample, Origin::text(0, 7, 1, 42)),
            (sample, Origin::text(0, 9, 1, 0)),
        ]));
        rows.push(sample, Origin::byte(1, 1234, 7));
        rows.push(sample, Origin::byte(1, 1300, 8));
        rows.push(sample, Origin::text(2, 3, 4, 0));
        let seen: Vec<(usize, Place, i64)> = rows.iter().map(|(_, o)| (o.file, o.place, o.utc_ns)).collect();
        let text = |line, column| Place::Text { line, column };
        assert_eq!(
            seen,
            vec![
                (0, text(5, 1), 0),
                (0, text(6, 1), 0),
                (0, text(7, 1), 42),
                (0, text(9, 1), 0),
                (1, Place::Byte(1234), 7),
                (1, Place::Byte(1300), 8),
                (2, text(3, 4), 0),
            ]
        );
        assert_eq!(rows.chunks.len(), 3, "one run per file");
        let mut lines = Vec::new();
        rows.each_mut(|s, o| {
            s.time_s = o.utc_ns as f64;
            lines.push(o.place);
        });
        assert_eq!(lines.len(), 7);
        assert_eq!(rows.first().map(|(s, _)| s.time_s), Some(0.0));
    }
}
