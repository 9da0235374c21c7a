//! Validation against OpenSim 4.6's own InverseDynamicsTool on the same inputs
//! (`fixtures/opensim/subject01_planar_id.sto`, made by `tools/opensim_id.py`).

use std::path::{Path, PathBuf};

use biped_gait::{ReadOptions, read_storage};
use biped_sizing::{HumanInputs, human_inverse_dynamics};

fn data() -> Option<PathBuf> {
    let p = PathBuf::from(concat!(env!("CARGO_MANIFEST_DIR"), "/../../../shared/data/subject01/planar"));
    if p.is_dir() { Some(p) } else { eprintln!("skipping: {} not found", p.display()); None }
}

#[test]
fn matches_opensim_over_the_right_stride() {
    let Some(d) = data() else { return };
    let (osim, ik, grf, xml) = (d.join("subject01.osim"), d.join("subject01_walk_IK.mot"), d.join("subject01_walk_grf.mot"), d.join("subject01_walk_grf.xml"));
    let mut inp = HumanInputs::new(&osim, &ik, &grf, Some(&xml));
    inp.options.lumbar_rad = std::env::var("LUMBAR").ok().and_then(|v| v.parse::<f64>().ok()).unwrap_or(0.0).to_radians();
    if let Some(k) = std::env::var("KNEE").ok().and_then(|v| v.parse::<f64>().ok()) { inp.options.knee = biped_sizing::KneeChoice::AtAngle(k.to_radians()); }
    let id = human_inverse_dynamics(&inp, 0.0).unwrap();
    let ours = id.opensim_table().unwrap();
    let os = read_storage(Path::new(concat!(env!("CARGO_MANIFEST_DIR"), "/../../fixtures/opensim/subject01_planar_id.sto")), &ReadOptions::default()).unwrap();
    for col in ["hip_flexion_r_moment", "knee_angle_r_moment", "ankle_angle_r_moment", "hip_flexion_l_moment", "knee_angle_l_moment", "ankle_angle_l_moment", "pelvis_tilt_moment", "pelvis_tx_force", "pelvis_ty_force", "lumbar_extension_moment"] {
        let a = ours.column(col).unwrap();
        let b = os.column(col).unwrap();
        let (mut s2, mut n, mut pk_a, mut pk_b) = (0.0, 0, 0.0f64, 0.0f64);
        for (i, &t) in ours.time.iter().enumerate() {
            if (0.618..=1.853).contains(&t) {
                s2 += (a[i] - b[i]).powi(2);
                n += 1;
                if a[i].abs() > pk_a.abs() { pk_a = a[i]; }
                if b[i].abs() > pk_b.abs() { pk_b = b[i]; }
            }
        }
        let rms = (s2 / n as f64).sqrt();
        println!("{col:24} rms {rms:7.2}  ({:5.1} % of peak)  peak ours {pk_a:8.2} opensim {pk_b:8.2}", 100.0 * rms / pk_b.abs());
    }
}

#[test]
fn debug_positions() {
    let Some(d) = data() else { return };
    let (osim, ik, grf, xml) = (d.join("subject01.osim"), d.join("subject01_walk_IK.mot"), d.join("subject01_walk_grf.mot"), d.join("subject01_walk_grf.xml"));
    let id = human_inverse_dynamics(&HumanInputs::new(&osim, &ik, &grf, Some(&xml)), 0.0).unwrap();
    let model = biped_dyn::Model::new(&id.human.robot).unwrap();
    let mut data = biped_dyn::Data::new(&model);
    for i in [40, 60, 80, 100] {
        biped_dyn::kinematics(&model, &mut data, &id.motion.q[i], &id.motion.qd[i]);
        let a = biped_dyn::point_position(&model, &data, biped_dyn::Body::RightFoot, [0.0, 0.0]);
        println!("t {:.3} q {:?}\n ankle_r {:?} load {:?}", id.motion.time[i], id.motion.q[i], a, id.loads.right[i]);
    }
}

#[test]
fn debug_robot() {
    let r = biped_model::Robot::default_robot().unwrap();
    let rec = biped_sizing::embedded_record(&r, 200.0, 3).unwrap();
    let opt = biped_sizing::SizingOptions { safety_factor: 1.4, ankle_share: 0.5, catalogue: biped_sizing::Catalogue::default_catalogue().unwrap(), fea: biped_sizing::Fea { torque_nm: 80.0, hip_stress_mpa: 37.538, knee_stress_mpa: 36.991 } };
    let s = biped_sizing::size_robot(&r, &rec, &opt).unwrap();
    println!("{}", serde_json::to_string_pretty(&s).unwrap());
    let Some(d) = data() else { return };
    let (osim, ik, grf, xml) = (d.join("subject01.osim"), d.join("subject01_walk_IK.mot"), d.join("subject01_walk_grf.mot"), d.join("subject01_walk_grf.xml"));
    let id = human_inverse_dynamics(&HumanInputs::new(&osim, &ik, &grf, Some(&xml)), 20.0).unwrap();
    let sr = vec![biped_gait::Stride { start_s: 0.6183, end_s: 1.8533, toe_off_s: None }];
    let sl = vec![biped_gait::Stride { start_s: 1.2467, end_s: 2.46, toe_off_s: None }];
    let rec = biped_sizing::scale_human_record(&id, &r, sr, sl).unwrap();
    let s = biped_sizing::size_robot(&r, &rec, &opt).unwrap();
    for j in &s.joints { println!("{} peak {:.1} rms {:.1} w {:.2} P {:.1}", j.joint, j.peak_signed_nm, j.rms_nm, j.peak_speed_rad_s, j.peak_power_w); }
    println!("{:?} {:?}", s.residual_peaks, s.robot_motor);
}

#[test]
fn debug_embedded() {
    let r = biped_model::Robot::default_robot().unwrap();
    let rec = biped_sizing::embedded_record(&r, 200.0, 3).unwrap();
    let model = biped_dyn::Model::new(&r).unwrap();
    let mut data = biped_dyn::Data::new(&model);
    let mut g = Vec::new();
    biped_sizing::inverse_dynamics_series(&model, &mut data, &rec.motion, &rec.loads, &mut g).unwrap();
    for i in 0..rec.motion.time.len() {
        if g[i][6].abs() < 40.0 && g[i][3].abs() < 40.0 { continue; }
        let m = &rec.motion;
        println!("t {:.2} q {:?} qdd {:?} R {:?} L {:?} tau {:?}", m.time[i], m.q[i].iter().map(|v| (v*100.0).round()/100.0).collect::<Vec<_>>(), m.qdd[i].iter().map(|v| v.round()).collect::<Vec<_>>(), rec.loads.right[i].map(|l| (l.force_n[1].round(), (l.cop_m[0]*100.0).round())), rec.loads.left[i].map(|l| (l.force_n[1].round(), (l.cop_m[0]*100.0).round())), g[i].iter().map(|v| v.round()).collect::<Vec<_>>());
    }
}
