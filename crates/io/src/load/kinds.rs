//! One data row of each file kind (tracks, sensors, attitude, truth, ownship), checked
//! and kept with its place in its file (method §1, §11.2).

use super::finish::describe;
use super::{
    AngleUnit, AttitudeColumns, AttitudeSample, GeodeticColumns, GeodeticPosition, LoadError, Origin,
    OwnshipSample, RowNames, RowReader, Run, Sample, SensorsColumns, TracksColumns, TrialLoader, TruthRow,
};

impl TrialLoader {
    pub(super) fn add_track_row(
        &mut self,
        reader: &RowReader<'_>,
        cols: TracksColumns,
        names: &RowNames,
        file: usize,
    ) -> Result<(), LoadError> {
        let sensor = match cols.sensor {
            Some(i) => reader.text(i)?,
            None => names.tracks_sensor(),
        };
        let target = match cols.target {
            Some(i) => reader.text(i)?,
            None => names.target(),
        };
        let (time_s, utc_ns) = Self::time_of(reader, cols.time)?;
        // method §12: an absent column or an empty field is "not measured" (NaN).
        let mut range_m = f64::NAN;
        if let Some((index, unit)) = cols.range
            && let Some(range) = reader.optional_number(index)?
        {
            if range < 0.0 {
                return Err(reader.invalid(index, "is negative; a range must be >= 0"));
            }
            range_m = range * unit.metres();
            if range_m > super::csv_rows::MAX_MAGNITUDE {
                return Err(reader.invalid(index, "is beyond 1e15 m, too large to be a measurement"));
            }
        }
        let mut azimuth_rad = f64::NAN;
        if let Some((index, unit)) = cols.azimuth
            && let Some(azimuth) = reader.optional_number(index)?
        {
            azimuth_rad = unit.to_radians(azimuth);
        }
        let mut elevation_rad = f64::NAN;
        if let Some((index, unit)) = cols.elevation
            && let Some(elevation) = reader.optional_number(index)?
        {
            // Checked in the file's own unit (after conversion for mils, which have no exact 90°).
            let beyond = match unit {
                AngleUnit::Degrees => elevation.abs() > 90.0,
                AngleUnit::Radians => elevation.abs() > std::f64::consts::FRAC_PI_2,
                AngleUnit::Mils => AngleUnit::Mils.to_radians(elevation).abs() > std::f64::consts::FRAC_PI_2,
            };
            if beyond {
                return Err(reader.invalid(index, "is beyond ±90°"));
            }
            elevation_rad = unit.to_radians(elevation);
        }
        if range_m.is_nan() && azimuth_rad.is_nan() && elevation_rad.is_nan() {
            let first = [
                cols.range.map(|c| c.0),
                cols.azimuth.map(|c| c.0),
                cols.elevation.map(|c| c.0),
            ]
            .into_iter()
            .flatten()
            .min()
            .unwrap_or(cols.time.index);
            return Err(reader.error(
                first,
                "the row measures nothing: range, azimuth and elevation are all empty".to_owned(),
            ));
        }
        let range_rate_mps = match cols.range_rate {
            Some(i) => reader.optional_number(i)?.unwrap_or(f64::NAN),
            None => f64::NAN,
        };
        let origin = Origin::text(file, reader.row.line, cols.time.index + 1, utc_ns);
        let sample = Sample {
            time_s,
            range_m,
            azimuth_rad,
            elevation_rad,
            range_rate_mps,
        };
        // Rows come in runs of one (sensor, target): the run being read is kept apart,
        // so a row costs no key allocation and no map search.
        match &mut self.current_run {
            Some(((s, t), run)) if s == sensor && t == target => run.push(sample, origin),
            _ => {
                self.end_run();
                self.current_run = Some((
                    (sensor.to_owned(), target.to_owned()),
                    Run::starting(sample, origin),
                ));
            }
        }
        Ok(())
    }

    /// Moves the run of rows being read into the series.
    pub(super) fn end_run(&mut self) {
        if let Some((key, run)) = self.current_run.take() {
            self.series.entry(key).or_default().push_run(run);
        }
    }

    pub(super) fn add_sensor_row(
        &mut self,
        reader: &RowReader<'_>,
        cols: SensorsColumns,
        file: usize,
    ) -> Result<(), LoadError> {
        let sensor = reader.text(cols.sensor)?.to_owned();
        let position = [
            reader.number(cols.x)?,
            reader.number(cols.y)?,
            reader.number(cols.z)?,
        ];
        let origin = Origin::text(file, reader.row.line, cols.sensor + 1, 0);
        if let Some((_, first)) = self.mounts.get(&sensor) {
            return Err(LoadError::at(
                reader.file,
                reader.row.line,
                cols.sensor + 1,
                format!(
                    "sensor `{sensor}` is given twice in sensors files (first at {})",
                    describe(&self.files, *first, reader.file)
                ),
            ));
        }
        self.mounts.insert(sensor, (position, origin));
        Ok(())
    }

    pub(super) fn add_attitude_row(
        &mut self,
        reader: &RowReader<'_>,
        cols: AttitudeColumns,
        file: usize,
    ) -> Result<(), LoadError> {
        let (time_s, utc_ns) = Self::time_of(reader, cols.time)?;
        let degrees = |(index, unit): (usize, AngleUnit)| -> Result<f64, LoadError> {
            let value = reader.number(index)?;
            Ok(match unit {
                AngleUnit::Degrees => value,
                AngleUnit::Radians => value.to_degrees(),
                AngleUnit::Mils => value * 360.0 / 6400.0,
            })
        };
        let sample = AttitudeSample {
            time_s,
            heading_deg: degrees(cols.heading)?,
            pitch_deg: degrees(cols.pitch)?,
            roll_deg: degrees(cols.roll)?,
        };
        let origin = Origin::text(file, reader.row.line, cols.time.index + 1, utc_ns);
        self.attitude.push((sample, origin));
        Ok(())
    }

    /// Latitude, longitude and ellipsoidal height of a geodetic row (method §11.2).
    pub(super) fn position_of(
        reader: &RowReader<'_>,
        cols: GeodeticColumns,
    ) -> Result<GeodeticPosition, LoadError> {
        let latitude_deg = reader.number(cols.latitude)?;
        if !(-90.0..=90.0).contains(&latitude_deg) {
            return Err(reader.invalid(cols.latitude, "is not a latitude (it must lie in [-90°, 90°])"));
        }
        let longitude_deg = reader.number(cols.longitude)?;
        if !(-180.0..=360.0).contains(&longitude_deg) {
            return Err(reader.invalid(
                cols.longitude,
                "is not a longitude (it must lie in [-180°, 360°])",
            ));
        }
        let (height, unit) = cols.height;
        Ok(GeodeticPosition {
            latitude_deg,
            longitude_deg,
            height_m: reader.number(height)? * unit.metres(),
        })
    }

    pub(super) fn add_truth_row(
        &mut self,
        reader: &RowReader<'_>,
        cols: GeodeticColumns,
        names: &RowNames,
        file: usize,
    ) -> Result<(), LoadError> {
        let sensor = match cols.sensor {
            Some(i) => reader.text(i)?.to_owned(),
            None => names.truth_sensor().to_owned(),
        };
        let target = match cols.target {
            Some(i) => reader.text(i)?.to_owned(),
            None => names.target().to_owned(),
        };
        let (time_s, utc_ns) = Self::time_of(reader, cols.time)?;
        let position = Self::position_of(reader, cols)?;
        let origin = Origin::text(file, reader.row.line, cols.time.index + 1, utc_ns);
        self.truth.push((
            TruthRow {
                sensor,
                target,
                time_s,
                position,
            },
            origin,
        ));
        Ok(())
    }

    pub(super) fn add_ownship_row(
        &mut self,
        reader: &RowReader<'_>,
        cols: GeodeticColumns,
        file: usize,
    ) -> Result<(), LoadError> {
        let (time_s, utc_ns) = Self::time_of(reader, cols.time)?;
        let position = Self::position_of(reader, cols)?;
        let origin = Origin::text(file, reader.row.line, cols.time.index + 1, utc_ns);
        self.ownship.push((OwnshipSample { time_s, position }, origin));
        Ok(())
    }
}
