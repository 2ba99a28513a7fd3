//! Wrong input never panics: random and hostile command lines, and extreme parameters
//! through the library API, give a sky or gensky's refusal (status 0 or 1).

use gensky_rs::{cli, Brightness, Site, SkyParams, SkyType, SunPosition};

#[test]
fn random_command_lines_are_answered_without_panic() {
    let words: [&[u8]; 28] = [
        b"-ang",
        b"3",
        b"21",
        b"12",
        b"+12",
        b"12:",
        b":",
        b"",
        b"-",
        b"+",
        b"-a",
        b"-m",
        b"-y",
        b"-R",
        b"-B",
        b"nan",
        b"-inf",
        b"1e308",
        b"99999999999999999999",
        b"-2147483648",
        b"\xff\xfe",
        b"12EST",
        b"12\xc3\xa9",
        b"0x1p-1074",
        b"-defaults",
        b"+i",
        b"-c",
        b"24:60",
    ];
    let mut r = rad_testkit::Xorshift64(0x2545_f491_4f6c_dd1d);
    for _ in 0..20_000 {
        let n = r.below(9);
        let args: Vec<&[u8]> = (0..n).map(|_| words[r.below(words.len())]).collect();
        let out = cli::run(b"gensky", &args);
        assert!(out.status == 0 || out.status == 1, "{args:?}");
        if out.status == 1 {
            assert!(
                out.stdout.is_empty() && out.stderr.starts_with(b"gensky"),
                "{args:?}"
            );
        }
    }
}

#[test]
fn extreme_parameters_compute_without_panic() {
    let values = [
        0.0,
        -0.0,
        1e308,
        -1e308,
        f64::INFINITY,
        f64::NEG_INFINITY,
        f64::NAN,
        5e-324,
        91.0,
    ];
    let ints = [i32::MIN, -1, 0, 1, 2, 12, 13, 29, 31, 32, i32::MAX];
    let mut n = 0;
    for &v in &values {
        for &k in &ints {
            for sky_type in [
                SkyType::Clear,
                SkyType::Overcast,
                SkyType::Uniform,
                SkyType::Intermediate,
            ] {
                for sun_position in [
                    SunPosition::Time {
                        month: 3,
                        day: 21,
                        hour: v,
                        solar_time: k & 1 == 0,
                    },
                    SunPosition::Time {
                        month: k,
                        day: k,
                        hour: 12.0,
                        solar_time: false,
                    },
                    SunPosition::Angles {
                        altitude: v,
                        azimuth: v,
                    },
                ] {
                    let p = SkyParams {
                        sun_position,
                        year: k,
                        site: Site {
                            latitude: v,
                            longitude: v,
                            meridian: 0.0,
                        },
                        sky_type,
                        sun: true,
                        zenith: Brightness::Irradiance(v),
                        solar: Brightness::Irradiance(v),
                        turbidity: v,
                        ground_reflectance: v,
                        attenuated_sun: None,
                    };
                    if let Ok(sky) = p.compute() {
                        let _ = sky.to_rad_text(&["gensky"]);
                        let _ = sky.sky_function().brightness(glam::DVec3::Z);
                    }
                    n += 1;
                }
            }
        }
    }
    assert_eq!(n, values.len() * ints.len() * 4 * 3);
}
