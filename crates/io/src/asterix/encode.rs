//! A CAT048 writer, for the simulator's `--asterix` files and the decoder's tests. It
//! writes the four items Boresight reads and, by `extras`, items the reader must skip
//! by their own length rules.

use super::Plot;

/// Items beside the four Boresight reads, to exercise the length rules: a set of the
/// flags below.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct Extras(pub u8);

impl Extras {
    /// I048/020 with one extension octet (extended item).
    pub const DESCRIPTOR_EXTENSION: u8 = 1;
    /// I048/130 with two subfields (compound item).
    pub const PLOT_CHARACTERISTICS: u8 = 2;
    /// I048/250 with two Mode S MB parts (repetitive item).
    pub const MODE_S: u8 = 4;
    /// I048/200 (fixed) and I048/170 (extended).
    pub const TRACK_STATUS: u8 = 8;
    /// An SP item (explicit).
    pub const SP_ITEM: u8 = 16;

    /// A different mix for each record number, so a file holds all of them.
    #[must_use]
    pub fn cycling(index: usize) -> Self {
        let mut flags = 0;
        for (divisor, flag) in [
            (2, Self::DESCRIPTOR_EXTENSION),
            (3, Self::PLOT_CHARACTERISTICS),
            (5, Self::MODE_S),
            (7, Self::SP_ITEM),
        ] {
            if index.is_multiple_of(divisor) {
                flags |= flag;
            }
        }
        if !index.is_multiple_of(2) {
            flags |= Self::TRACK_STATUS;
        }
        Extras(flags)
    }

    fn has(self, flag: u8) -> bool {
        self.0 & flag != 0
    }
}

/// One CAT048 record: its field specification and items in FRN order.
#[must_use]
pub fn record(plot: &Plot, extras: Extras) -> Vec<u8> {
    let mut present = [false; 28];
    let mut items: Vec<(usize, Vec<u8>)> = Vec::new();
    let mut put = |frn: usize, bytes: Vec<u8>| {
        present[frn - 1] = true;
        items.push((frn, bytes));
    };
    put(1, vec![plot.sac, plot.sic]);
    let tod = plot.time_of_day.to_be_bytes();
    put(2, tod[1..].to_vec());
    // I048/020: single SSR plot (TYP 010), with an extension when asked.
    put(
        3,
        if extras.has(Extras::DESCRIPTOR_EXTENSION) {
            vec![0x41, 0x00]
        } else {
            vec![0x40]
        },
    );
    let mut position = plot.rho.to_be_bytes().to_vec();
    position.extend(plot.theta.to_be_bytes());
    put(4, position);
    if extras.has(Extras::PLOT_CHARACTERISTICS) {
        put(7, vec![0b1010_0000, 0x12, 0x34]);
    }
    if extras.has(Extras::MODE_S) {
        let mut mb = vec![2];
        mb.extend((0..16).map(|i| i as u8));
        put(10, mb);
    }
    put(11, (plot.track & 0x0FFF).to_be_bytes().to_vec());
    if extras.has(Extras::TRACK_STATUS) {
        put(13, vec![0x01, 0x20, 0x40, 0x00]);
        put(14, vec![0x41, 0x10]);
    }
    if extras.has(Extras::SP_ITEM) {
        put(27, vec![0x04, 0xAB, 0xCD, 0xEF]);
    }
    items.sort_by_key(|(frn, _)| *frn);
    let last = present.iter().rposition(|p| *p).unwrap_or(0);
    let octets = last / 7 + 1;
    let mut out = vec![0u8; octets];
    for (i, &p) in present.iter().enumerate().take(octets * 7) {
        if p {
            out[i / 7] |= 0x80 >> (i % 7);
        }
    }
    for octet in out.iter_mut().take(octets - 1) {
        *octet |= 1;
    }
    for (_, bytes) in items {
        out.extend(bytes);
    }
    out
}

/// A data block of one category around records.
#[must_use]
pub fn block(category: u8, records: &[Vec<u8>]) -> Vec<u8> {
    let body: usize = records.iter().map(Vec::len).sum();
    let len = u16::try_from(body + 3).unwrap_or(u16::MAX);
    let mut out = vec![category];
    out.extend(len.to_be_bytes());
    for r in records {
        out.extend(r);
    }
    out
}

/// A CAT034 north marker (I034/010, /000, /030), a block other than CAT048.
#[must_use]
pub fn cat034_north_marker(sac: u8, sic: u8, time_of_day: u32) -> Vec<u8> {
    let tod = time_of_day.to_be_bytes();
    block(34, &[vec![0xE0, sac, sic, 0x01, tod[1], tod[2], tod[3]]])
}

/// A classic little-endian pcap capture (Ethernet) of UDP datagrams to port 8600, one
/// per payload, every third behind an 802.1Q tag.
#[must_use]
pub fn pcap(payloads: &[Vec<u8>]) -> Vec<u8> {
    let to_port: Vec<(u16, Vec<u8>)> = payloads.iter().map(|p| (8600, p.clone())).collect();
    pcap_to_ports(&to_port)
}

/// [`pcap`] with each datagram's destination port.
#[must_use]
pub fn pcap_to_ports(payloads: &[(u16, Vec<u8>)]) -> Vec<u8> {
    pcap_stamped(payloads, 0)
}

/// [`pcap_to_ports`] with the packets stamped a second apart from `first_unix_s` (a
/// capture's clock, which dates the ASTERIX times of day inside).
#[must_use]
pub fn pcap_stamped(payloads: &[(u16, Vec<u8>)], first_unix_s: u32) -> Vec<u8> {
    let mut out = Vec::new();
    out.extend(0xA1B2_C3D4u32.to_le_bytes());
    out.extend(2u16.to_le_bytes());
    out.extend(4u16.to_le_bytes());
    out.extend([0u8; 8]);
    out.extend(65_535u32.to_le_bytes());
    out.extend(1u32.to_le_bytes());
    for (i, (port, payload)) in payloads.iter().enumerate() {
        let mut frame = vec![
            0x01, 0x00, 0x5E, 0x00, 0x00, 0x01, 0x02, 0x00, 0x00, 0x00, 0x00, 0x01,
        ];
        if i % 3 == 2 {
            frame.extend([0x81, 0x00, 0x00, 0x0A]);
        }
        frame.extend([0x08, 0x00]);
        let udp_len = u16::try_from(payload.len() + 8).unwrap_or(u16::MAX);
        let ip_len = udp_len.saturating_add(20);
        frame.extend([0x45, 0x00]);
        frame.extend(ip_len.to_be_bytes());
        frame.extend([0x00, 0x00, 0x40, 0x00, 0x40, 17, 0x00, 0x00]);
        frame.extend([10, 0, 0, 1, 239, 0, 0, 1]);
        frame.extend(8600u16.to_be_bytes());
        frame.extend(port.to_be_bytes());
        frame.extend(udp_len.to_be_bytes());
        frame.extend([0x00, 0x00]);
        frame.extend(payload);
        let seconds = first_unix_s.saturating_add(u32::try_from(i).unwrap_or(u32::MAX));
        out.extend(seconds.to_le_bytes());
        out.extend(0u32.to_le_bytes());
        let len = u32::try_from(frame.len()).unwrap_or(u32::MAX);
        out.extend(len.to_le_bytes());
        out.extend(len.to_le_bytes());
        out.extend(frame);
    }
    out
}
