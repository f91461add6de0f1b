//! The rows read turned into one trial: renames applied, the clock's epoch, truth in
//! the ship frame, sorting, and every check across files (method §1, §11).

use boresight_core::clock::NS_PER_S;

use super::{
    BTreeMap, Coverage, FileTimes, LoadError, LoadNote, Origin, OwnshipSample, Parameter, Place, Renames,
    Rows, Series, TimeFormat, Trial, TrialLoader, TruthRow, attitude_at, truth_measurement,
};

impl TrialLoader {
    /// Places times on the trial's clock (method §11.1), the truth in the ship frame
    /// (§11.3), sorts, checks duplicates across files and returns the trial.
    ///
    /// # Errors
    /// Relative times beside absolute ones; truth without ownship; a truth sensor named
    /// like a tracks sensor; the same (sensor, target, time), attitude time or ownship
    /// time twice.
    pub fn finish(self) -> Result<Trial, LoadError> {
        let TrialLoader {
            progress: _,
            files,
            series: mut raw_series,
            mut mounts,
            mut attitude,
            mut truth,
            mut ownship,
            file_times,
            current_kind: _,
            first_truth_file,
            mut notes,
            profiles: _,
            date: _,
            asterix_clock: _,
            asterix_counts,
            renames,
            current_run,
            cancel: _,
            block_bytes: _,
        } = self;
        debug_assert!(current_run.is_none(), "every read ends its run");
        if let Some(renames) = &renames {
            rename_all(renames, &mut raw_series, &mut truth, &mut notes);
        }
        let epoch = clock_epoch(&files, &file_times, &raw_series, &truth)?;
        if let Some(epoch) = epoch {
            let on_clock = |time_s: &mut f64, origin: &Origin| match file_times
                .get(origin.file)
                .and_then(|t| t.format)
            {
                // Exact integer nanoseconds from the epoch, then one rounding.
                Some(TimeFormat::Utc) => {
                    *time_s = (origin.utc_ns - epoch * NS_PER_S) as f64 / NS_PER_S as f64;
                }
                Some(TimeFormat::Unix) => *time_s -= epoch as f64,
                _ => {}
            };
            for rows in raw_series.values_mut() {
                rows.each_mut(|sample, origin| on_clock(&mut sample.time_s, origin));
            }
            for (sample, origin) in &mut attitude {
                on_clock(&mut sample.time_s, origin);
            }
            for (row, origin) in &mut truth {
                on_clock(&mut row.time_s, origin);
            }
            for (sample, origin) in &mut ownship {
                on_clock(&mut sample.time_s, origin);
            }
        }
        let error_at = |origin: Origin, message: String| error_at(&files, origin, message);
        let duplicate = |first: Origin, second: Origin, what: String| {
            error_at(
                second,
                format!("{what} appears twice (first at {})", describe(&files, first, "?")),
            )
        };
        // One time twice in a sorted time series is an error naming both places.
        let no_repeated_time = |times: &mut dyn Iterator<Item = (f64, Origin)>, what: &str| {
            let mut previous: Option<(f64, Origin)> = None;
            for (time, origin) in times {
                if let Some((before, first)) = previous
                    && before == time
                {
                    return Err(duplicate(first, origin, format!("{what} time_s {time}")));
                }
                previous = Some((time, origin));
            }
            Ok(())
        };
        attitude.sort_by(|a, b| a.0.time_s.total_cmp(&b.0.time_s));
        no_repeated_time(&mut attitude.iter().map(|(a, o)| (a.time_s, *o)), "attitude")?;
        let attitude = without_origins(&attitude);
        ownship.sort_by(|a, b| a.0.time_s.total_cmp(&b.0.time_s));
        no_repeated_time(
            &mut ownship.iter().map(|(o, origin)| (o.time_s, *origin)),
            "ownship",
        )?;
        let ownship = without_origins(&ownship);
        let antenna_mount = mounts.remove(GNSS_MOUNT).map(|(m, _)| m);
        let mut truth_sensors: Vec<String> = Vec::new();
        if let Some((file, line, column)) = first_truth_file {
            if ownship.is_empty() {
                return Err(error_at(
                    Origin::text(file, line, column, 0),
                    "truth positions need the ship's own position: load an ownship file".into(),
                ));
            }
            check_truth_names(&files, &truth, &raw_series)?;
            if antenna_mount.is_none() {
                notes.push(LoadNote::NoGnssMount);
            }
            check_truth_on_the_ship_clock(&files, &truth, &ownship, epoch)?;
            let mut outside = 0;
            for (row, origin) in truth {
                let (attitude_now, _) = attitude_at(&attitude, row.time_s);
                let mount = antenna_mount.unwrap_or([0.0; 3]);
                let Some(measured) =
                    truth_measurement(&ownship, row.time_s, row.position, attitude_now, mount)
                else {
                    outside += 1;
                    continue;
                };
                if !truth_sensors.contains(&row.sensor) {
                    truth_sensors.push(row.sensor.clone());
                }
                raw_series
                    .entry((row.sensor, row.target))
                    .or_default()
                    .push(measured, origin);
            }
            if outside > 0 {
                notes.push(LoadNote::TruthOutsideOwnship { rows: outside });
            }
            truth_sensors.sort();
        }
        let partial = coverage_of(&files, &raw_series);
        let mut series = Vec::with_capacity(raw_series.len());
        for ((sensor, target), rows) in raw_series {
            let samples = rows.into_sorted().map_err(|(first, second, time_s)| {
                duplicate(
                    first,
                    second,
                    format!("measurement of sensor `{sensor}`, target `{target}` at time_s {time_s}"),
                )
            })?;
            series.push(Series {
                sensor,
                target,
                samples,
            });
        }
        Ok(Trial {
            files,
            series,
            mounts: mounts.into_iter().map(|(k, (v, _))| (k, v)).collect(),
            attitude,
            notes,
            epoch_unix_s: epoch,
            truth_sensors,
            ownship,
            antenna_mount,
            partial,
            asterix: asterix_counts,
        })
    }
}

/// A truth sensor with more than half its rows outside the ownship span is on another
/// clock: a load error naming both spans, at its first row outside.
fn check_truth_on_the_ship_clock(
    files: &[String],
    truth: &[(TruthRow, Origin)],
    ownship: &[OwnshipSample],
    epoch: Option<i64>,
) -> Result<(), LoadError> {
    let (Some(first), Some(last)) = (ownship.first(), ownship.last()) else {
        return Ok(());
    };
    let ownship_span = (first.time_s, last.time_s);
    let mut sensors: Vec<&str> = truth.iter().map(|(row, _)| row.sensor.as_str()).collect();
    sensors.sort_unstable();
    sensors.dedup();
    for sensor in sensors {
        let rows: Vec<&(TruthRow, Origin)> = truth.iter().filter(|(row, _)| row.sensor == sensor).collect();
        let is_outside = |t: f64| t < ownship_span.0 || t > ownship_span.1;
        let outside: Vec<&&(TruthRow, Origin)> =
            rows.iter().filter(|(row, _)| is_outside(row.time_s)).collect();
        let times = rows.iter().map(|(row, _)| row.time_s);
        let truth_span = (
            times.clone().fold(f64::INFINITY, f64::min),
            times.fold(f64::NEG_INFINITY, f64::max),
        );
        let off = super::truth_span::TruthOffClock {
            sensor,
            outside: outside.len(),
            rows: rows.len(),
            truth_span,
            ownship_span,
        };
        if off.loses_most()
            && let Some((_, origin)) = outside.first()
        {
            return Err(error_at(files, *origin, off.message(epoch)));
        }
    }
    Ok(())
}

/// The values alone, in a buffer of their own size (collecting in place would keep the
/// larger buffer of the pairs for the whole session).
fn without_origins<T: Copy>(pairs: &[(T, Origin)]) -> Vec<T> {
    let mut values = Vec::with_capacity(pairs.len());
    values.extend(pairs.iter().map(|(value, _)| *value));
    values
}

/// Moves every series and truth row to its new names; series that meet under one name
/// are merged (a clash of times is then found like any other).
fn rename_all(
    renames: &Renames,
    series: &mut BTreeMap<(String, String), Rows>,
    truth: &mut [(TruthRow, Origin)],
    notes: &mut Vec<LoadNote>,
) {
    let names: Vec<(String, String)> = series
        .keys()
        .cloned()
        .chain(truth.iter().map(|(t, _)| (t.sensor.clone(), t.target.clone())))
        .collect();
    let names: Vec<(&str, &str)> = names.iter().map(|(s, t)| (s.as_str(), t.as_str())).collect();
    let unused = renames.unused(&names);
    if !unused.is_empty() {
        notes.push(LoadNote::RenameUnused {
            file: renames.file().to_owned(),
            lines: unused,
        });
    }
    for ((sensor, target), samples) in std::mem::take(series) {
        let key = renames.apply(&sensor, &target).unwrap_or((sensor, target));
        series.entry(key).or_default().append(samples);
    }
    for (row, _) in truth {
        renames.rename(&mut row.sensor, &mut row.target);
    }
}

/// method §12: for each sensor with an incomplete row, how many rows lack each
/// coordinate and where its first incomplete row is in load order.
fn coverage_of(files: &[String], series: &BTreeMap<(String, String), Rows>) -> BTreeMap<String, Coverage> {
    let mut out: BTreeMap<String, (Coverage, Origin)> = BTreeMap::new();
    let mut rows: BTreeMap<&str, usize> = BTreeMap::new();
    for ((sensor, _), samples) in series {
        *rows.entry(sensor.as_str()).or_default() += samples.len();
        for (sample, origin) in samples.iter().filter(|(s, _)| !s.is_complete()) {
            let (coverage, first) = out.entry(sensor.clone()).or_insert_with(|| {
                (
                    Coverage {
                        rows: 0,
                        missing: [0; 3],
                        first_incomplete: String::new(),
                    },
                    origin,
                )
            });
            for (missing, p) in coverage.missing.iter_mut().zip(Parameter::ALL) {
                *missing += usize::from(sample.coordinate(p).is_none());
            }
            let place = |o: &Origin| (o.file, o.place);
            if place(&origin) < place(first) {
                *first = origin;
            }
        }
    }
    out.into_iter()
        .map(|(sensor, (mut coverage, first))| {
            coverage.rows = rows[sensor.as_str()];
            let file = files.get(first.file).map_or("?", String::as_str);
            coverage.first_incomplete = match first.place {
                Place::Byte(offset) => format!("{file}:@{offset}"),
                Place::Text { line, .. } => format!("{file}:{line}"),
            };
            (sensor, coverage)
        })
        .collect()
}

/// The sensors-file row that gives the GNSS antenna's body position (method §11.2).
pub const GNSS_MOUNT: &str = "gnss";

/// A truth sensor may not share a tracks sensor's name: the error is at the later file.
fn check_truth_names(
    files: &[String],
    truth: &[(TruthRow, Origin)],
    series: &BTreeMap<(String, String), Rows>,
) -> Result<(), LoadError> {
    let mut first_tracks_row: BTreeMap<&str, Origin> = BTreeMap::new();
    for ((sensor, _), samples) in series {
        if let Some((_, origin)) = samples.first() {
            first_tracks_row.entry(sensor.as_str()).or_insert(origin);
        }
    }
    for (row, origin) in truth {
        let Some(tracks_origin) = first_tracks_row.get(row.sensor.as_str()) else {
            continue;
        };
        let (later, earlier) = if tracks_origin.file > origin.file {
            (*tracks_origin, *origin)
        } else {
            (*origin, *tracks_origin)
        };
        return Err(error_at(
            files,
            later,
            format!(
                "sensor `{}` is both a truth sensor and a tracks sensor (also at {}); give the truth its own sensor name",
                row.sensor,
                describe(files, earlier, "?")
            ),
        ));
    }
    Ok(())
}

/// method §11.1: with absolute times, every file with times must have them, and the epoch
/// is the earliest tracks or truth time, truncated to the whole second.
fn clock_epoch(
    files: &[String],
    file_times: &[FileTimes],
    series: &BTreeMap<(String, String), Rows>,
    truth: &[(TruthRow, Origin)],
) -> Result<Option<i64>, LoadError> {
    if !file_times
        .iter()
        .any(|t| t.format.is_some_and(TimeFormat::is_absolute))
    {
        return Ok(None);
    }
    if let Some((index, relative)) = file_times
        .iter()
        .enumerate()
        .find(|(_, t)| t.format == Some(TimeFormat::Relative))
    {
        return Err(LoadError::at(
            files.get(index).map_or("?", String::as_str),
            relative.header_line,
            relative.column,
            "`time_s` beside absolute times in other files: relative times cannot be placed on the clock; give this file `time_utc` or `time_unix_s`",
        ));
    }
    let whole_second = |time_s: f64, origin: &Origin| -> i64 {
        match file_times.get(origin.file).and_then(|t| t.format) {
            Some(TimeFormat::Utc) => origin.utc_ns.div_euclid(NS_PER_S),
            _ => time_s.floor() as i64,
        }
    };
    let earliest = series
        .values()
        .flat_map(Rows::iter)
        .map(|(s, o)| whole_second(s.time_s, &o))
        .chain(truth.iter().map(|(r, o)| whole_second(r.time_s, o)))
        .min();
    Ok(Some(earliest.unwrap_or(0)))
}

/// `file:line:column` of an origin; `current` names the file being read (not yet in `files`).
/// A load error at a row's place: `FILE:LINE:COLUMN` or `FILE:@OFFSET`.
fn error_at(files: &[String], origin: Origin, message: String) -> LoadError {
    let file = files.get(origin.file).map_or("?", String::as_str);
    match origin.place {
        Place::Byte(offset) => LoadError::AtByte {
            file: file.to_owned(),
            offset,
            message,
        },
        Place::Text { line, column } => LoadError::at(file, line, column as usize, message),
    }
}

pub(super) fn describe(files: &[String], origin: Origin, current: &str) -> String {
    let file = files.get(origin.file).map_or(current, String::as_str);
    match origin.place {
        Place::Byte(offset) => format!("{file}:@{offset}"),
        Place::Text { line, column } => format!("{file}:{line}:{column}"),
    }
}
