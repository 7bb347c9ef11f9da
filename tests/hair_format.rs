//! `.hair` reader/writer: round trips, every malformed-input error, and the real TressFX grooms.

use std::path::{Path, PathBuf};

use glam::Vec3;
use vkhair::hair::format::{
    read_hair_file_raw, HAS_COLORS, HAS_POINTS, HAS_SEGMENTS, HAS_THICKNESS, HAS_TRANSPARENCY,
    HEADER_SIZE,
};
use vkhair::hair::{read_hair_file, write_hair_file, Groom, HairError, HairFile};

const BAD: &str = "bad.hair";

fn bad() -> &'static Path {
    Path::new(BAD)
}

/// Three strands of 1, 3 and 2 segments (2 + 4 + 3 = 9 points), every attribute varying.
fn varied_groom() -> Groom {
    let counts = [2u32, 4, 3];
    let n: u32 = counts.iter().sum();
    let mut strand_offsets = vec![0];
    for c in counts {
        strand_offsets.push(strand_offsets.last().unwrap() + c);
    }
    let f = |i: u32| i as f32;
    Groom {
        points: (0..n)
            .map(|i| Vec3::new(f(i), -f(i) * 0.5, 0.25 + f(i)))
            .collect(),
        strand_offsets,
        thickness: (0..n).map(|i| 0.01 * f(i + 1)).collect(),
        transparency: (0..n).map(|i| f(i) / f(n)).collect(),
        colors: (0..n)
            .map(|i| Vec3::new(f(i) / 9.0, 0.5, 1.0 - f(i) / 9.0))
            .collect(),
    }
}

/// `strands` strands of `points` points each, constant attributes.
fn uniform_groom(strands: u32, points: u32) -> Groom {
    let n = strands * points;
    Groom {
        points: (0..n).map(|i| Vec3::splat(i as f32)).collect(),
        strand_offsets: (0..=strands).map(|s| s * points).collect(),
        thickness: vec![0.07; n as usize],
        transparency: vec![0.25; n as usize],
        colors: vec![Vec3::new(0.55, 0.35, 0.2); n as usize],
    }
}

fn varied_bytes() -> Vec<u8> {
    HairFile::from_groom(&varied_groom(), "varied")
        .unwrap()
        .to_bytes()
}

fn parse_err(bytes: &[u8]) -> HairError {
    match HairFile::parse(bytes, bad()) {
        Ok(_) => panic!("malformed input was accepted"),
        Err(e) => e,
    }
}

/// Asserts the message is one line starting with the path and containing every `parts`.
fn assert_msg(e: &HairError, parts: &[&str]) {
    let msg = e.to_string();
    assert!(msg.starts_with(&format!("{BAD}: ")), "{msg}");
    assert!(!msg.contains('\n'), "{msg}");
    for p in parts {
        assert!(msg.contains(p), "{msg:?} lacks {p:?}");
    }
}

fn put_u32(bytes: &mut [u8], offset: usize, v: u32) {
    bytes[offset..offset + 4].copy_from_slice(&v.to_le_bytes());
}

/// A bare header with the given counts and defaults 1.0 / 0.0 / white.
fn header(hair_count: u32, point_count: u32, arrays: u32, d_segments: u32) -> Vec<u8> {
    let mut h = vec![0u8; HEADER_SIZE];
    h[..4].copy_from_slice(b"HAIR");
    for (i, v) in [hair_count, point_count, arrays, d_segments]
        .into_iter()
        .enumerate()
    {
        put_u32(&mut h, 4 + 4 * i, v);
    }
    for (i, f) in [1.0f32, 0.0, 1.0, 1.0, 1.0].into_iter().enumerate() {
        put_u32(&mut h, 20 + 4 * i, f.to_bits());
    }
    h
}

fn scratch_path(name: &str) -> PathBuf {
    std::env::temp_dir().join(format!("vkhair-test-{}-{name}.hair", std::process::id()))
}

// ---- round trips ----

#[test]
fn round_trip_varied_groom_with_all_arrays() {
    let groom = varied_groom();
    let file = HairFile::from_groom(&groom, "varied").unwrap();
    assert_eq!(file.segments.as_deref(), Some(&[1u16, 3, 2][..]));
    let all = HAS_SEGMENTS | HAS_POINTS | HAS_THICKNESS | HAS_TRANSPARENCY | HAS_COLORS;
    assert_eq!(file.arrays(), all);
    let bytes = file.to_bytes();
    assert_eq!(bytes.len(), HEADER_SIZE + 3 * 2 + 9 * (12 + 4 + 4 + 12));
    let back = HairFile::parse(&bytes, bad()).unwrap();
    assert_eq!(back, file);
    assert_eq!(back.to_groom(), groom);

    let path = scratch_path("varied");
    write_hair_file(&path, &groom, "varied").unwrap();
    let read = read_hair_file(&path);
    let raw = read_hair_file_raw(&path);
    std::fs::remove_file(&path).unwrap();
    assert_eq!(read.unwrap(), groom);
    assert_eq!(raw.unwrap().info, "varied");
}

#[test]
fn round_trip_points_only_uses_defaults() {
    let groom = uniform_groom(5, 4);
    let file = HairFile::from_groom(&groom, "").unwrap();
    assert_eq!(file.arrays(), HAS_POINTS);
    assert_eq!((file.hair_count, file.d_segments), (5, 3));
    assert_eq!(file.d_thickness, 0.07);
    assert_eq!(file.d_transparency, 0.25);
    assert_eq!(file.d_color, [0.55, 0.35, 0.2]);
    let bytes = file.to_bytes();
    assert_eq!(bytes.len(), HEADER_SIZE + 20 * 12);
    assert_eq!(HairFile::parse(&bytes, bad()).unwrap().to_groom(), groom);
}

#[test]
fn write_read_write_is_byte_exact() {
    for groom in [varied_groom(), uniform_groom(3, 2)] {
        let first = HairFile::from_groom(&groom, "byte exact")
            .unwrap()
            .to_bytes();
        let second = HairFile::parse(&first, bad()).unwrap().to_bytes();
        assert_eq!(first, second);
        let third = HairFile::from_groom(
            &HairFile::parse(&second, bad()).unwrap().to_groom(),
            "byte exact",
        );
        assert_eq!(third.unwrap().to_bytes(), first);
    }
}

#[test]
fn negative_zero_is_not_merged_with_zero() {
    let mut groom = uniform_groom(2, 2);
    groom.transparency = vec![0.0, -0.0, 0.0, 0.0];
    let file = HairFile::from_groom(&groom, "").unwrap();
    assert!(file.transparency.is_some());
    let back = HairFile::parse(&file.to_bytes(), bad()).unwrap().to_groom();
    assert!(back.transparency[1].is_sign_negative());
}

#[test]
fn info_is_trimmed_and_cut_at_a_char_boundary() {
    let mut file = HairFile::from_groom(&uniform_groom(1, 2), "").unwrap();
    file.info = "é".repeat(50); // 100 bytes, 2 per char
    let bytes = file.to_bytes();
    assert_eq!(bytes.len(), HEADER_SIZE + 24);
    let back = HairFile::parse(&bytes, bad()).unwrap();
    assert_eq!(back.info, "é".repeat(43)); // 86 bytes <= 87, NUL follows
    file.info = "before\0after".into();
    assert_eq!(
        HairFile::parse(&file.to_bytes(), bad()).unwrap().info,
        "before"
    );
}

#[test]
fn uniform_strands_longer_than_u16_need_no_segments_array() {
    let groom = uniform_groom(2, 70_001);
    let file = HairFile::from_groom(&groom, "").unwrap();
    assert_eq!((file.segments.is_none(), file.d_segments), (true, 70_000));
    assert_eq!(
        HairFile::parse(&file.to_bytes(), bad()).unwrap().to_groom(),
        groom
    );
}

// ---- malformed files ----

#[test]
fn wrong_signature() {
    let mut bytes = varied_bytes();
    bytes[..4].copy_from_slice(b"RIAH");
    let e = parse_err(&bytes);
    assert!(
        matches!(&e, HairError::BadSignature { found, .. } if found == b"RIAH"),
        "{e}"
    );
    assert_msg(&e, &["signature", "RIAH"]);
}

#[test]
fn truncated_header() {
    let bytes = varied_bytes();
    for len in [0, 3, 4, 40, HEADER_SIZE - 1] {
        let e = parse_err(&bytes[..len]);
        assert!(
            matches!(e, HairError::TooShort { len: l, .. } if l == len),
            "{e}"
        );
        assert_msg(&e, &[&format!("{len} bytes"), "header"]);
    }
}

#[test]
fn truncated_each_array_names_the_first_missing_strand() {
    let bytes = varied_bytes();
    // Array starts: segments at 128 (3 x 2 bytes), then 9 points of 12, 4, 4, 12 bytes.
    let seg = HEADER_SIZE;
    let pts = seg + 6;
    let thick = pts + 9 * 12;
    let transp = thick + 9 * 4;
    let col = transp + 9 * 4;
    // (array, start, stride, elements kept, expected strand). Strands own points 0-1, 2-5, 6-8.
    let cases = [
        ("segments", seg, 2, 1, 1),
        ("points", pts, 12, 0, 0),
        ("points", pts, 12, 2, 1),
        ("points", pts, 12, 5, 1),
        ("thickness", thick, 4, 6, 2),
        ("transparency", transp, 4, 3, 1),
        ("colors", col, 12, 8, 2),
    ];
    for (array, start, stride, kept, strand) in cases {
        let cut = start + kept * stride + stride / 2; // mid-element, never at a boundary
        let e = parse_err(&bytes[..cut]);
        match &e {
            HairError::Truncated {
                array: a,
                strand: s,
                available,
                offset,
                ..
            } => {
                assert_eq!((*a, *s), (array, strand), "{e}");
                assert_eq!((*offset, *available), (start as u64, (cut - start) as u64));
            }
            _ => panic!("{array}: {e}"),
        }
        assert_msg(
            &e,
            &[
                &format!("truncated {array} array"),
                &format!("strand {strand} onward"),
            ],
        );
    }
}

#[test]
fn trailing_bytes_are_rejected() {
    let mut bytes = varied_bytes();
    let end = bytes.len() as u64;
    bytes.extend_from_slice(&[0; 5]);
    let e = parse_err(&bytes);
    assert!(
        matches!(e, HairError::TrailingBytes { count: 5, end: x, .. } if x == end),
        "{e}"
    );
    assert_msg(&e, &["5 unexpected trailing bytes"]);
}

#[test]
fn header_counts_disagreeing_with_file_length() {
    // point_count too large for the data: the points array is truncated.
    let mut bytes = header(2, 6, HAS_POINTS, 2);
    bytes.extend_from_slice(&[0u8; 4 * 12]);
    let e = parse_err(&bytes);
    assert!(
        matches!(
            e,
            HairError::Truncated {
                array: "points",
                strand: 1,
                ..
            }
        ),
        "{e}"
    );
    // hair_count too small for the data: the points run past the counts.
    let mut bytes = header(1, 3, HAS_POINTS, 2);
    bytes.extend_from_slice(&[0u8; 6 * 12]);
    let e = parse_err(&bytes);
    assert!(
        matches!(e, HairError::TrailingBytes { count: 36, .. }),
        "{e}"
    );
    // hair_count x (d_segments + 1) != point_count.
    let mut bytes = header(2, 5, HAS_POINTS, 2);
    bytes.extend_from_slice(&[0u8; 5 * 12]);
    let e = parse_err(&bytes);
    assert!(
        matches!(
            e,
            HairError::CountMismatch {
                point_count: 5,
                implied: 6,
                strand: None,
                ..
            }
        ),
        "{e}"
    );
    assert_msg(&e, &["point_count is 5", "d_segments 2"]);
}

#[test]
fn segment_sum_disagreeing_with_point_count_names_the_strand() {
    let mut bytes = varied_bytes();
    put_u32(&mut bytes, 8, 5); // 9 points stored; strand 1 (points 2..6) runs past 5
    let e = parse_err(&bytes);
    assert!(
        matches!(
            e,
            HairError::CountMismatch {
                point_count: 5,
                implied: 9,
                strand: Some(1),
                ..
            }
        ),
        "{e}"
    );
    assert_msg(&e, &["sum of (segments + 1)", "strand 1"]);
    put_u32(&mut bytes, 8, 12); // more points claimed than the strands use
    let e = parse_err(&bytes);
    assert!(
        matches!(
            e,
            HairError::CountMismatch {
                implied: 9,
                strand: None,
                ..
            }
        ),
        "{e}"
    );
}

#[test]
fn non_finite_values_name_array_strand_and_point() {
    let seg = HEADER_SIZE;
    let pts = seg + 6;
    let (thick, transp) = (pts + 9 * 12, pts + 9 * 16);
    let col = transp + 9 * 4;
    // (array, byte offset of the bad float, strand, point within strand, file point)
    let cases = [
        ("points", pts + 4 * 12 + 8, 1, 2, 4), // z of point 4
        ("points", pts, 0, 0, 0),
        ("thickness", thick + 8 * 4, 2, 2, 8),
        ("transparency", transp + 2 * 4, 1, 0, 2),
        ("colors", col + 6 * 12 + 4, 2, 0, 6),
    ];
    for (value, label) in [
        (f32::NAN, "NaN"),
        (f32::INFINITY, "inf"),
        (f32::NEG_INFINITY, "-inf"),
    ] {
        for (array, offset, strand, point, index) in cases {
            let mut bytes = varied_bytes();
            put_u32(&mut bytes, offset, value.to_bits());
            let e = parse_err(&bytes);
            match &e {
                HairError::NonFinite {
                    array: a,
                    strand: s,
                    point: p,
                    index: i,
                    ..
                } => {
                    assert_eq!((*a, *s, *p, *i), (array, strand, point, index), "{e}")
                }
                _ => panic!("{array}: {e}"),
            }
            let strand_txt = format!("strand {strand}, point {point}");
            assert_msg(&e, &[array, label, &strand_txt]);
        }
    }
}

#[test]
fn non_finite_or_negative_defaults_are_rejected() {
    for (offset, field) in [
        (20, "d_thickness"),
        (24, "d_transparency"),
        (36, "d_color.b"),
    ] {
        let mut bytes = varied_bytes();
        put_u32(&mut bytes, offset, f32::NAN.to_bits());
        let e = parse_err(&bytes);
        assert!(
            matches!(e, HairError::BadDefault { field: f, .. } if f == field),
            "{e}"
        );
        assert_msg(&e, &[field, "NaN"]);
    }
    let mut bytes = varied_bytes();
    put_u32(&mut bytes, 20, (-1.0f32).to_bits());
    let e = parse_err(&bytes);
    assert!(
        matches!(
            e,
            HairError::BadDefault {
                field: "d_thickness",
                ..
            }
        ),
        "{e}"
    );
}

#[test]
fn negative_thickness_is_rejected_but_out_of_range_color_is_not() {
    let mut groom = varied_groom();
    groom.colors[3] = Vec3::new(1.5, -0.25, 2.0);
    groom.transparency[0] = 1.25;
    let file = HairFile::from_groom(&groom, "").unwrap();
    let mut bytes = file.to_bytes();
    assert_eq!(HairFile::parse(&bytes, bad()).unwrap().to_groom(), groom);
    put_u32(
        &mut bytes,
        HEADER_SIZE + 6 + 9 * 12 + 5 * 4,
        (-0.5f32).to_bits(),
    );
    let e = parse_err(&bytes);
    assert!(
        matches!(
            e,
            HairError::NegativeThickness {
                strand: 1,
                point: 3,
                index: 5,
                ..
            }
        ),
        "{e}"
    );
    assert_msg(&e, &["negative thickness -0.5", "strand 1, point 3"]);
}

#[test]
fn zero_strands_no_points_and_unknown_arrays() {
    let e = parse_err(&header(0, 0, HAS_POINTS, 1));
    assert!(matches!(e, HairError::ZeroStrands { .. }), "{e}");
    assert_msg(&e, &["hair_count is 0"]);
    let e = parse_err(&header(1, 2, HAS_SEGMENTS | HAS_THICKNESS, 1));
    assert!(matches!(e, HairError::NoPoints { .. }), "{e}");
    assert_msg(&e, &["no points array"]);
    let e = parse_err(&header(1, 2, HAS_POINTS | 0x40, 1));
    assert!(
        matches!(e, HairError::UnknownArrays { bits: 0x40, .. }),
        "{e}"
    );
}

#[test]
fn zero_segment_strands_are_rejected() {
    let mut bytes = header(3, 5, HAS_SEGMENTS | HAS_POINTS, 0);
    for s in [1u16, 0, 1] {
        bytes.extend_from_slice(&s.to_le_bytes());
    }
    bytes.extend_from_slice(&[0u8; 5 * 12]);
    let e = parse_err(&bytes);
    assert!(
        matches!(e, HairError::ZeroSegmentStrand { strand: 1, .. }),
        "{e}"
    );
    assert_msg(&e, &["strand 1 has 0 segments"]);
    let mut bytes = header(2, 2, HAS_POINTS, 0);
    bytes.extend_from_slice(&[0u8; 2 * 12]);
    let e = parse_err(&bytes);
    assert!(matches!(e, HairError::ZeroDefaultSegments { .. }), "{e}");
}

#[test]
fn absurd_counts_fail_without_allocating() {
    let all = HAS_SEGMENTS | HAS_POINTS | HAS_THICKNESS | HAS_TRANSPARENCY | HAS_COLORS;
    let max = u32::MAX;
    let e = parse_err(&header(max, max, all, 0));
    assert!(
        matches!(
            e,
            HairError::Truncated {
                array: "segments",
                expected_bytes: 8_589_934_590,
                strand: 0,
                ..
            }
        ),
        "{e}"
    );
    assert_msg(&e, &["8589934590 bytes", "strand 0 onward"]);
    // One strand of 2^32 - 1 points: consistent counts, 48 GiB of points that are not there.
    let mut bytes = header(1, max, HAS_POINTS, max - 1);
    bytes.extend_from_slice(&[0; 100]);
    let e = parse_err(&bytes);
    assert!(
        matches!(
            e,
            HairError::Truncated {
                array: "points",
                expected_bytes: 51_539_607_540,
                available: 100,
                ..
            }
        ),
        "{e}"
    );
    // d_segments + 1 overflows u32.
    let e = parse_err(&header(max, max, HAS_POINTS, max));
    assert!(matches!(e, HairError::CountMismatch { .. }), "{e}");
    let e = parse_err(&header(max, max, HAS_POINTS, 1));
    assert!(matches!(e, HairError::CountMismatch { .. }), "{e}");
}

#[test]
fn every_prefix_of_a_valid_file_is_an_error() {
    for bytes in [
        varied_bytes(),
        HairFile::from_groom(&uniform_groom(3, 3), "x")
            .unwrap()
            .to_bytes(),
    ] {
        assert!(HairFile::parse(&bytes, bad()).is_ok());
        for len in 0..bytes.len() {
            let e = parse_err(&bytes[..len]);
            assert!(
                matches!(e, HairError::TooShort { .. } | HairError::Truncated { .. }),
                "{len}: {e}"
            );
            assert!(e.to_string().starts_with(BAD));
        }
    }
}

#[test]
fn corrupted_header_bytes_never_panic() {
    let good = varied_bytes();
    for i in 0..HEADER_SIZE {
        for v in [0u8, 1, 0x7F, 0x80, 0xFF, good[i] ^ 1] {
            let mut bytes = good.clone();
            bytes[i] = v;
            if let Err(e) = HairFile::parse(&bytes, bad()) {
                assert!(e.to_string().starts_with(BAD), "{e}");
            }
        }
    }
}

// ---- writing and I/O ----

#[test]
fn too_many_segments_in_a_mixed_groom() {
    let mut groom = uniform_groom(1, 2);
    let n = 2 + 70_001;
    groom.points = (0..n).map(|i| Vec3::splat(i as f32)).collect();
    groom.strand_offsets = vec![0, 2, n];
    groom.thickness = vec![0.1; n as usize];
    groom.transparency = vec![0.0; n as usize];
    groom.colors = vec![Vec3::ONE; n as usize];
    let path = scratch_path("too-many");
    let e = write_hair_file(&path, &groom, "").unwrap_err();
    assert!(!path.exists());
    assert!(
        matches!(
            e,
            HairError::TooManySegments {
                strand: 1,
                segments: 70_000,
                ..
            }
        ),
        "{e}"
    );
    let msg = e.to_string();
    assert!(
        msg.starts_with(&path.display().to_string()) && msg.contains("strand 1"),
        "{msg}"
    );
}

#[test]
fn invalid_grooms_are_refused_by_the_writer() {
    let mut groom = varied_groom();
    groom.thickness[4] = f32::NAN;
    let e = HairFile::from_groom(&groom, "").unwrap_err();
    assert!(
        matches!(
            e,
            HairError::NonFinite {
                array: "thickness",
                strand: 1,
                point: 2,
                ..
            }
        ),
        "{e}"
    );
    assert!(e.to_string().starts_with("<in-memory groom>: "), "{e}");
    let mut groom = varied_groom();
    groom.strand_offsets[1] = 1; // a one-point strand
    let e = HairFile::from_groom(&groom, "").unwrap_err();
    assert!(matches!(e, HairError::InvalidGroom { .. }), "{e}");
    let empty = Groom::new();
    assert!(matches!(
        HairFile::from_groom(&empty, ""),
        Err(HairError::ZeroStrands { .. })
    ));
}

#[test]
fn validate_catches_hand_built_inconsistencies() {
    let mut file = HairFile::from_groom(&varied_groom(), "").unwrap();
    file.colors.as_mut().unwrap().pop();
    let e = file.validate(bad()).unwrap_err();
    assert!(
        matches!(
            e,
            HairError::ArrayLength {
                array: "colors",
                len: 8,
                expected: 9,
                ..
            }
        ),
        "{e}"
    );
    let _ = file.to_groom(); // inconsistent, but must not panic
    let _ = file.to_bytes();
    file.hair_count = u32::MAX;
    file.segments = None;
    file.d_segments = u32::MAX;
    assert!(file.validate(bad()).is_err());
    let g = file.to_groom(); // bounded by the points actually present
    assert!(g.strand_offsets.len() <= 10);
}

#[test]
fn missing_file_is_an_io_error_with_the_path() {
    let path = scratch_path("does-not-exist");
    let e = read_hair_file(&path).unwrap_err();
    assert!(matches!(e, HairError::Io { op: "read", .. }), "{e}");
    assert!(
        e.to_string().starts_with(&path.display().to_string()),
        "{e}"
    );
}

// ---- real grooms ----

fn tressfx_dir() -> Option<PathBuf> {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("../shared/data/tressfx");
    if dir.is_dir() {
        Some(dir)
    } else {
        eprintln!("skipping: ../shared/data/tressfx not found");
        None
    }
}

#[test]
fn real_tressfx_grooms() -> anyhow::Result<()> {
    let Some(dir) = tressfx_dir() else {
        return Ok(());
    };
    let cases = [
        ("ponytail_tressfx.hair", 4807, 16),
        ("testhair1_tressfx.hair", 10027, 4),
        ("bear_tressfx.hair", 48113, 4),
        ("ratboy_mohawk_tressfx.hair", 2228, 32),
    ];
    for (name, strands, points_per_strand) in cases {
        let path = dir.join(name);
        let bytes = std::fs::read(&path)?;
        let file = read_hair_file_raw(&path)?;
        assert_eq!(file.hair_count as usize, strands, "{name}");
        assert_eq!(file.point_count(), strands * points_per_strand, "{name}");
        assert_eq!(file.arrays(), HAS_POINTS, "{name}");
        assert_eq!(file.d_segments as usize, points_per_strand - 1, "{name}");
        // The stored file is already in canonical form.
        assert_eq!(file.to_bytes(), bytes, "{name}");

        let groom = read_hair_file(&path)?;
        groom.validate().map_err(anyhow::Error::msg)?;
        let stats = groom.stats();
        assert_eq!(
            (stats.strand_count, stats.point_count),
            (strands, strands * points_per_strand)
        );
        assert_eq!(
            (stats.min_segments, stats.max_segments),
            (points_per_strand - 1, points_per_strand - 1)
        );
        let (lo, hi) = (stats.bounds_min, stats.bounds_max);
        assert!(
            lo.is_finite() && hi.is_finite() && (hi - lo).min_element() > 0.0,
            "{name}: {lo} {hi}"
        );
        assert!(stats.mean_length > 0.0, "{name}");

        let again = HairFile::from_groom(&groom, &file.info)?;
        assert_eq!(again, file, "{name}");
        assert_eq!(again.to_groom(), groom, "{name}");
    }
    Ok(())
}
