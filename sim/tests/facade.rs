//! A building's façade as the sensor sees it: the face, the windows and
//! doors set back into it, and the balconies in front of it.

use std::path::Path;

use sim::shapes::Class;
use sim::{Scene, World};

/// Returns off a façade 8 m to the right of an exact ray caster, counted by
/// how far they lie from the centreline: (in front of the face, on it, on
/// the windows' and doors' backs 0.3 m behind it, on those backs below the
/// ground storey's sills at 0.75 m: on doors).
fn facade_returns(balconies: f64, door_every: u32) -> (usize, usize, usize, usize) {
    let yaml = format!(
        "seed: 5\nroad: {{ pieces: [ {{ straight: 100 }} ] }}\nego: {{ run_length: 50 }}\n\
         sensor: {{ beam_divergence: 0, range_noise_sigma: 0, dropout_probability: 0 }}\nobjects:\n  \
         - building: {{ length: 40, depth: 10, height: 12, facade: {{ window_depth: 0.3, balconies: {balconies}, door_every: {door_every} }} }}\n    \
         at: {{ s: 0, d: -8 }}\n"
    );
    let scene = Scene::from_yaml(&yaml, Path::new("facade.yaml")).unwrap_or_else(|e| panic!("{e}"));
    let scan = World::new(&scene, 0).initial_scan();
    let (mut front, mut face, mut back, mut doors) = (0, 0, 0, 0);
    for i in (0..scan.range.len()).filter(|&i| scan.has_return(i) && scan.class[i] == Class::Building) {
        let w = scan.world_point(i);
        let d = -scene.road.to_frenet(w[0], w[1]).1;
        match d {
            d if (7.99..=8.01).contains(&d) => face += 1,
            d if (8.29..=8.31).contains(&d) => {
                back += 1;
                doors += (w[2] < 0.7) as usize;
            }
            d if d < 7.99 => front += 1,
            // The windows' reveals, inside the face's layer.
            d if d < 8.29 => {}
            d => panic!("a return {d:.3} m out, behind the windows' backs"),
        }
    }
    (front, face, back, doors)
}

#[test]
fn a_facade_returns_from_its_face_and_its_windows_set_back() {
    let (front, face, back, _) = facade_returns(0.0, 0);
    assert_eq!(front, 0, "no balconies, nothing in front of the face");
    // The windows are 1.2 x 1.5 m of every 2.5 x 3 m of face: a fifth of it.
    let share = back as f64 / (face + back) as f64;
    assert!(face > 1000 && (0.1..0.35).contains(&share), "{face} returns on the face, {back} on the windows' backs");
}

#[test]
fn balconies_stand_in_front_of_the_face() {
    let (front, face, _, _) = facade_returns(1.0, 0);
    assert!(front > 500, "{front} returns off balconies in front of the face");
    assert!(face > 100, "{face} returns on the face");
}

#[test]
fn doors_open_the_ground_storey_below_its_sills() {
    assert_eq!(facade_returns(0.0, 0).3, 0, "no doors, the face is closed below the sills");
    // 16 windows on 40 m: doors at the middle one and 4 either side of it.
    let (_, _, _, one_in_four) = facade_returns(0.0, 4);
    let (_, _, _, one_in_eight) = facade_returns(0.0, 8);
    assert!(one_in_four > 20, "{one_in_four} returns on the doors");
    assert!(one_in_eight > 5 && one_in_eight < one_in_four, "{one_in_eight} returns on fewer doors");
}
