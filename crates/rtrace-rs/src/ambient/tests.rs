//! The ambient calculation as a whole, on analytic environments: exact values, view
//! factors, super-sampling, seeding, the cache's reuse and order of filling, bounce limits.

use super::*;

/// An environment of radiance `sky` for directions with dir.z > 0 and `ground` below,
/// as seen from anywhere (no geometry): the analytic case of a tilted plane under a
/// uniform sky.
struct Dome {
    sky: f64,
    ground: f64,
    local: AmbientLocal,
    rays: usize,
}

impl AmbientTracer for Dome {
    fn trace_ambient(
        &mut self,
        _p: &AmbientHit,
        dir: DVec3,
        _c: Rgb,
        _l: u32,
        _s: u64,
    ) -> Option<AmbientSample> {
        self.rays += 1;
        let l = if dir.z > 0.0 { self.sky } else { self.ground };
        Some(AmbientSample {
            colour: [l; 3],
            distance: FHUGE,
        })
    }
    fn occluded(&self, _o: DVec3, _d: DVec3, _l: f64) -> bool {
        false
    }
    fn ambient_local(&mut self) -> &mut AmbientLocal {
        &mut self.local
    }
    fn ambient_local_ref(&self) -> &AmbientLocal {
        &self.local
    }
}

fn hit(normal: DVec3, seed: u64) -> AmbientHit<'static> {
    AmbientHit {
        point: DVec3::ZERO,
        normal,
        weight: 1.0,
        ambient_level: 0,
        seed,
        modifier: None,
        order: u64::MAX,
    }
}

fn params(aa: f64, ad: i32) -> AmbientParams {
    AmbientParams {
        bounces: 1,
        accuracy: aa,
        divisions: ad,
        ..AmbientParams::default()
    }
}

#[test]
fn uniform_environment_gives_its_radiance_exactly() {
    // Every sample returns L, so the cosine-weighted estimate is L whatever the
    // sample directions: only rounding error (1e-12) is allowed.
    for aa in [0.0, 0.1] {
        let amb = Ambient::new(params(aa, 256), DVec3::splat(-1.0), 2.0, "").unwrap();
        let mut t = Dome {
            sky: 3.0,
            ground: 3.0,
            local: AmbientLocal::new(),
            rays: 0,
        };
        let mut aval = [0.5, 0.25, 0.1];
        amb.multambient(&mut t, &mut aval, &hit(DVec3::Z, 7), DVec3::Z);
        for (a, e) in aval.iter().zip([1.5, 0.75, 0.3]) {
            assert!((a - e).abs() < 1e-12, "aa {aa}: {a} vs {e}");
        }
    }
}

#[test]
fn tilted_plane_sees_sky_view_factor() {
    // A plane tilted by beta under a sky of radiance L, black ground: the ambient
    // value is L (1 + cos beta) / 2 (view factor to the sky). With -ad 4096
    // stratified samples the estimate's error is well under 1 % (the sky/ground
    // edge crosses about 64 of 4096 cells); the tolerance is 1 %.
    for beta in [0.0f64, 30.0, 60.0, 90.0, 120.0] {
        let b = beta.to_radians();
        let n = DVec3::new(b.sin(), 0.0, b.cos());
        let amb = Ambient::new(params(0.0, 4096), DVec3::splat(-1.0), 2.0, "").unwrap();
        let mut t = Dome {
            sky: 1.0,
            ground: 0.0,
            local: AmbientLocal::new(),
            rays: 0,
        };
        let mut aval = [1.0; 3];
        amb.multambient(&mut t, &mut aval, &hit(n, 11), n);
        let expect = (1.0 + b.cos()) / 2.0;
        assert!(
            (aval[1] - expect).abs() < 0.01,
            "beta {beta}: {} vs {expect}",
            aval[1]
        );
    }
}

#[test]
fn super_sampling_keeps_the_expected_value() {
    // -ad 64 -as 64 on the tilted plane: super-samples go where neighbours differ
    // (along the sky/ground edge); averaged over 200 seeds the estimate stays within
    // 1 % of the view factor (the per-seed error is a few %; 200 seeds divide it by 14).
    let beta = 60f64.to_radians();
    let n = DVec3::new(beta.sin(), 0.0, beta.cos());
    let mut p = params(0.0, 64);
    p.super_samples = 64;
    let amb = Ambient::new(p, DVec3::splat(-1.0), 2.0, "").unwrap();
    let mut sum = 0.0;
    let mut rays = 0;
    for seed in 0..200 {
        let mut t = Dome {
            sky: 1.0,
            ground: 0.0,
            local: AmbientLocal::new(),
            rays: 0,
        };
        let mut aval = [1.0; 3];
        amb.multambient(&mut t, &mut aval, &hit(n, seed), n);
        sum += aval[1];
        rays += t.rays;
    }
    assert!(rays > 200 * 64, "super-sampling happened");
    let expect = (1.0 + beta.cos()) / 2.0;
    assert!(
        (sum / 200.0 - expect).abs() < 0.01,
        "{} vs {expect}",
        sum / 200.0
    );
}

#[test]
fn same_seed_same_value_different_seed_different_noise() {
    let amb = Ambient::new(params(0.0, 64), DVec3::splat(-1.0), 2.0, "").unwrap();
    let n = DVec3::new(0.8, 0.0, 0.6);
    let run = |seed| {
        let mut t = Dome {
            sky: 1.0,
            ground: 0.2,
            local: AmbientLocal::new(),
            rays: 0,
        };
        let mut aval = [1.0; 3];
        amb.multambient(&mut t, &mut aval, &hit(n, seed), n);
        aval[0]
    };
    assert_eq!(run(5), run(5));
    assert_ne!(run(5), run(6));
}

/// A cache at -aa .1 -ad 128 in a 20 m cube under a uniform sky of radiance 1.
fn open_sky_cache() -> (Ambient, Dome) {
    let amb = Ambient::new(params(0.1, 128), DVec3::splat(-10.0), 20.0, "").unwrap();
    let t = Dome {
        sky: 1.0,
        ground: 0.0,
        local: AmbientLocal::new(),
        rays: 0,
    };
    (amb, t)
}

#[test]
fn cache_reuses_values_near_a_computed_one() {
    // Second lookup 1 mm away on the same plane must come from the cache (no rays).
    let (amb, mut t) = open_sky_cache();
    let mut a1 = [1.0; 3];
    amb.multambient(&mut t, &mut a1, &hit(DVec3::Z, 1), DVec3::Z);
    let rays = t.rays;
    // -ad 128 at weight 1: floor(sqrt(128) + 0.5) = 11 divisions per axis; equal
    // samples leave no variance for super-sampling.
    assert_eq!(rays, 121);
    let mut h = hit(DVec3::Z, 2);
    h.point = DVec3::new(0.001, 0.0, 0.0);
    let mut a2 = [1.0; 3];
    amb.multambient(&mut t, &mut a2, &h, DVec3::Z);
    assert_eq!(t.rays, rays);
    assert_eq!(t.local.len(), 1);
    // Open sky: the value is 1 to rounding (1e-9); 1 mm away the translational
    // gradient of sample points clamped at 1200 units moves it by ~1e-3/1200 at most.
    assert!((a1[1] - 1.0).abs() < 1e-9);
    assert!((a1[1] - a2[1]).abs() < 1e-6, "{a1:?} {a2:?}");
}

#[test]
fn cache_skips_values_made_later_in_the_order_of_filling() {
    // 6.0a's rpict fills its cache in scan order: a pixel cannot use a value made
    // for a pixel after it (issue 17's seams). A value made at order 50 is not
    // used at order 49 (a new one is computed: 121 more rays, see above) and is
    // used at 50 and after (no rays); merged into the shared cache, the values
    // keep their orders; a lookup at u64::MAX (rtrace's) may use every value.
    let (amb, mut t) = open_sky_cache();
    let at = |order: u64, x: f64| {
        let mut h = hit(DVec3::Z, order.wrapping_add(1));
        h.point = DVec3::new(x, 0.0, 0.0);
        h.order = order;
        h
    };
    let mut a = [1.0; 3];
    amb.multambient(&mut t, &mut a, &at(50, 0.0), DVec3::Z);
    assert_eq!((t.rays, t.local.len()), (121, 1));
    amb.multambient(&mut t, &mut a, &at(51, 0.001), DVec3::Z);
    amb.multambient(&mut t, &mut a, &at(50, 0.001), DVec3::Z);
    assert_eq!((t.rays, t.local.len()), (121, 1));
    amb.multambient(&mut t, &mut a, &at(49, 0.001), DVec3::Z);
    assert_eq!((t.rays, t.local.len()), (242, 2));
    // The value made at 49 serves order 49 from now on.
    amb.multambient(&mut t, &mut a, &at(49, 0.002), DVec3::Z);
    assert_eq!(t.rays, 242);
    // Merged into the shared cache the orders stay with the values.
    let mut amb = amb;
    amb.merge(std::mem::take(&mut t.local)).unwrap();
    amb.multambient(&mut t, &mut a, &at(48, 0.0), DVec3::Z);
    assert_eq!(t.rays, 363);
    amb.multambient(&mut t, &mut a, &at(u64::MAX, 0.0), DVec3::Z);
    assert_eq!(t.rays, 363);
}

#[test]
fn ambient_bounce_limit_and_lists_fall_back_to_av() {
    let mut p = params(0.0, 64);
    p.value = [0.1, 0.2, 0.3];
    p.list = AmbientList::Exclude(vec!["glass_mat".into()]);
    let amb = Ambient::new(p, DVec3::splat(-1.0), 2.0, "").unwrap();
    let mut t = Dome {
        sky: 1.0,
        ground: 1.0,
        local: AmbientLocal::new(),
        rays: 0,
    };
    let mut h = hit(DVec3::Z, 3);
    h.modifier = Some("glass_mat");
    let mut a = [1.0; 3];
    amb.multambient(&mut t, &mut a, &h, DVec3::Z);
    assert_eq!(a, [0.1, 0.2, 0.3]);
    h.modifier = Some("wall");
    h.ambient_level = 1; // -ab 1 reached
    let mut a = [1.0; 3];
    amb.multambient(&mut t, &mut a, &h, DVec3::Z);
    assert_eq!(a, [0.1, 0.2, 0.3]);
    assert_eq!(t.rays, 0);
}
