//! The loader's rows before they become a trial (SPEC §1): each with where it came
//! from, gathered per series in chunks.

use crate::analysis::trial::Sample;

/// Where a loaded value came from, for duplicate errors that name both places, and the
/// row's `time_utc` in nanoseconds since 1970 (SPEC §11.1), kept exact until the epoch
/// is known; 0 for other time formats, whose value is in the row's own `time_s`.
#[derive(Debug, Clone, Copy)]
pub(super) struct Origin {
    pub file: usize,
    pub place: Place,
    pub utc_ns: i64,
}

/// Where in its file a row is: 32 bytes an `Origin` with it, held for every row while
/// a trial loads.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord)]
pub(super) enum Place {
    /// A text file's line and 1-based column.
    Text { line: u64, column: u32 },
    /// The byte offset of a record in a binary file (SPEC §13), which has no lines.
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
}

/// One series' rows as loaded, in load order, in chunks (a run of a file's part, an
/// ASTERIX file's rows): merging parts and files moves chunks and never copies rows,
/// and the rows become samples one chunk at a time.
#[derive(Debug, Default)]
pub(super) struct Rows {
    chunks: Vec<Vec<(Sample, Origin)>>,
}

/// Runs shorter than this are copied onto the last chunk rather than kept as chunks
/// of their own, so rows of interleaved series cost no allocation each.
const SMALLEST_CHUNK: usize = 4096;

impl Rows {
    pub fn len(&self) -> usize {
        self.chunks.iter().map(Vec::len).sum()
    }

    pub fn first(&self) -> Option<&(Sample, Origin)> {
        self.chunks.iter().find_map(|c| c.first())
    }

    pub fn iter(&self) -> impl Iterator<Item = &(Sample, Origin)> {
        self.chunks.iter().flatten()
    }

    pub fn iter_mut(&mut self) -> impl Iterator<Item = &mut (Sample, Origin)> {
        self.chunks.iter_mut().flatten()
    }

    pub fn push(&mut self, row: (Sample, Origin)) {
        match self.chunks.last_mut() {
            Some(last) => last.push(row),
            None => self.chunks.push(vec![row]),
        }
    }

    /// A run of rows read one after another.
    pub fn push_run(&mut self, mut run: Vec<(Sample, Origin)>) {
        match self.chunks.last_mut() {
            Some(last) if run.len() < SMALLEST_CHUNK => last.append(&mut run),
            _ if run.is_empty() => {}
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
            let mut times = self.iter().map(|(s, _)| s.time_s);
            times.next().is_none_or(|first| {
                times
                    .try_fold(first, |previous, t| (previous < t).then_some(t))
                    .is_some()
            })
        };
        if increasing {
            // Recorded in order, as most files are: no sort, one chunk at a time.
            let mut samples = Vec::with_capacity(self.len());
            for chunk in self.chunks {
                samples.extend(chunk.iter().map(|(s, _)| *s));
            }
            return Ok(samples);
        }
        let mut rows = Vec::with_capacity(self.len());
        for chunk in self.chunks {
            rows.extend(chunk);
        }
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

    fn times(samples: &[Sample]) -> Vec<f64> {
        samples.iter().map(|s| s.time_s).collect()
    }

    #[test]
    fn chunks_in_order_become_samples_in_order_and_others_are_sorted() {
        let mut rows = Rows::default();
        rows.push_run(vec![row(1.0, 2), row(2.0, 3)]);
        let mut later = Rows::default();
        later.push_run(
            (0..SMALLEST_CHUNK)
                .map(|i| row(3.0 + i as f64, 10 + i as u64))
                .collect(),
        );
        rows.append(later);
        rows.push(row(1e6, 99));
        assert_eq!(rows.len(), SMALLEST_CHUNK + 3);
        let samples = rows.into_sorted().unwrap();
        assert_eq!(samples.len(), SMALLEST_CHUNK + 3);
        assert!(samples.windows(2).all(|p| p[0].time_s < p[1].time_s));

        let mut rows = Rows::default();
        rows.push_run(vec![row(5.0, 2), row(1.0, 3)]);
        rows.push_run(vec![row(3.0, 4)]);
        assert_eq!(times(&rows.into_sorted().unwrap()), vec![1.0, 3.0, 5.0]);
    }

    #[test]
    fn a_repeated_time_names_the_earlier_row_first() {
        let line = |o: Origin| match o.place {
            Place::Text { line, .. } => line,
            Place::Byte(_) => 0,
        };
        let mut rows = Rows::default();
        rows.push_run(vec![row(2.0, 7), row(1.0, 8)]);
        rows.push_run(vec![row(2.0, 9)]);
        let (first, second, time_s) = rows.into_sorted().unwrap_err();
        assert_eq!((line(first), line(second), time_s), (7, 9, 2.0));
        // In order but for one repeat: not mistaken for increasing.
        let mut rows = Rows::default();
        rows.push_run(vec![row(1.0, 2), row(1.0, 3), row(4.0, 4)]);
        assert!(rows.into_sorted().is_err());
    }
}
