//! method §13: the UDP payloads of a classic pcap capture (Ethernet with or without
//! 802.1Q tags, Linux cooked v1 and v2, raw IPv4), each with its byte offset in the file.

/// Link types (tcpdump.org/linktypes.html).
const LINKTYPE_ETHERNET: u32 = 1;
const LINKTYPE_RAW: u32 = 101;
const LINKTYPE_LINUX_SLL: u32 = 113;
const LINKTYPE_IPV4: u32 = 228;
const LINKTYPE_LINUX_SLL2: u32 = 276;

const ETHERTYPE_IPV4: u16 = 0x0800;
const ETHERTYPE_VLAN: u16 = 0x8100;
const ETHERTYPE_QINQ: u16 = 0x88A8;
const IP_PROTOCOL_UDP: u8 = 17;

/// Whether the bytes start with a pcap file header (either byte order, µs or ns).
#[must_use]
pub(crate) fn is_pcap(bytes: &[u8]) -> bool {
    byte_order(bytes).is_some()
}

/// `Some(true)` for a little-endian capture.
fn byte_order(bytes: &[u8]) -> Option<bool> {
    match bytes.get(..4)? {
        [0xD4, 0xC3, 0xB2, 0xA1] | [0x4D, 0x3C, 0xB2, 0xA1] => Some(true),
        [0xA1, 0xB2, 0xC3, 0xD4] | [0xA1, 0xB2, 0x3C, 0x4D] => Some(false),
        _ => None,
    }
}

/// One UDP datagram of a capture.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Datagram<'a> {
    /// The payload's byte offset in the file.
    pub offset: u64,
    pub destination_port: u16,
    pub payload: &'a [u8],
    /// The packet's capture time stamp, whole seconds since 1970 (the capturing
    /// machine's clock): it dates the ASTERIX times of day inside.
    pub captured_unix_s: i64,
}

/// A capture's UDP payloads, and how many packets carried something else.
#[derive(Debug, Default)]
pub(crate) struct Payloads<'a> {
    pub udp: Vec<Datagram<'a>>,
    /// Packets that are not IPv4/UDP, or are IP fragments, skipped.
    pub other_packets: usize,
}

/// A damaged capture: the offset of the packet record and what is wrong.
#[derive(Debug, Clone, PartialEq, Eq)]
pub(crate) struct CaptureError {
    pub offset: u64,
    pub message: String,
}

/// The UDP payloads of every packet.
///
/// # Errors
/// A truncated header or packet, or a link type other than the ones above.
pub(crate) fn udp_payloads(bytes: &[u8]) -> Result<Payloads<'_>, CaptureError> {
    let error = |offset: usize, message: String| CaptureError {
        offset: offset as u64,
        message,
    };
    let little = byte_order(bytes).ok_or_else(|| error(0, "not a pcap capture".into()))?;
    let word = |at: usize| -> Option<u32> {
        let b: [u8; 4] = bytes.get(at..at + 4)?.try_into().ok()?;
        Some(if little {
            u32::from_le_bytes(b)
        } else {
            u32::from_be_bytes(b)
        })
    };
    let link = word(20).ok_or_else(|| error(0, "the pcap file header is cut short".into()))?;
    if ![
        LINKTYPE_ETHERNET,
        LINKTYPE_RAW,
        LINKTYPE_LINUX_SLL,
        LINKTYPE_IPV4,
        LINKTYPE_LINUX_SLL2,
    ]
    .contains(&link)
    {
        return Err(error(
            20,
            format!("link type {link} is not read (Ethernet, Linux cooked and raw IPv4 are)"),
        ));
    }
    let mut out = Payloads::default();
    let mut at = 24;
    while at < bytes.len() {
        let captured = word(at + 8).ok_or_else(|| error(at, "a packet header is cut short".into()))? as usize;
        let start = at + 16;
        let Some(packet) = bytes.get(start..start + captured) else {
            return Err(error(
                at,
                format!("a packet of {captured} bytes runs past the end of the file"),
            ));
        };
        match ipv4_of(packet, link).and_then(|ip| udp_of(ip.1)) {
            Some((destination_port, payload)) => {
                let offset = payload.as_ptr() as usize - bytes.as_ptr() as usize;
                out.udp.push(Datagram {
                    offset: offset as u64,
                    destination_port,
                    payload,
                    captured_unix_s: word(at).map_or(0, i64::from),
                });
            }
            None => out.other_packets += 1,
        }
        at = start + captured;
    }
    Ok(out)
}

fn be16(bytes: &[u8], at: usize) -> Option<u16> {
    Some(u16::from_be_bytes(bytes.get(at..at + 2)?.try_into().ok()?))
}

/// The IPv4 packet inside a link-layer frame: (header length, packet).
fn ipv4_of(frame: &[u8], link: u32) -> Option<(usize, &[u8])> {
    let (ethertype, start) = match link {
        LINKTYPE_ETHERNET => {
            let mut at = 12;
            let mut ethertype = be16(frame, at)?;
            while ethertype == ETHERTYPE_VLAN || ethertype == ETHERTYPE_QINQ {
                at += 4;
                ethertype = be16(frame, at)?;
            }
            (ethertype, at + 2)
        }
        LINKTYPE_LINUX_SLL => (be16(frame, 14)?, 16),
        LINKTYPE_LINUX_SLL2 => (be16(frame, 0)?, 20),
        _ => (ETHERTYPE_IPV4, 0),
    };
    if ethertype != ETHERTYPE_IPV4 {
        return None;
    }
    let ip = frame.get(start..)?;
    let version_ihl = *ip.first()?;
    let header = usize::from(version_ihl & 0x0F) * 4;
    if version_ihl >> 4 != 4 || header < 20 || ip.len() < header {
        return None;
    }
    // Fragments: a datagram split over packets is not reassembled.
    let fragment = be16(ip, 6)?;
    if fragment & 0x3FFF != 0 || ip[9] != IP_PROTOCOL_UDP {
        return None;
    }
    let total = usize::from(be16(ip, 2)?).clamp(header, ip.len());
    Some((header, &ip[header..total]))
}

/// The destination port and payload of a UDP datagram (as far as it was captured).
fn udp_of(udp: &[u8]) -> Option<(u16, &[u8])> {
    let length = usize::from(be16(udp, 4)?);
    if length < 8 {
        return None;
    }
    Some((be16(udp, 2)?, udp.get(8..length.min(udp.len()))?))
}
