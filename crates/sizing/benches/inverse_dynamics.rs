//! Benchmarks of biped-sizing: one planar inverse-dynamics pass over the 2.5 s subject01
//! record (151 samples: τ = Dq̈ + Cq̇ + G − J_GRFᵀF_ext, eq. 3.26), the whole human pipeline
//! (read .osim/.mot/.xml, filter, differentiate, inverse dynamics), and the embedded-fixture
//! robot sizing; and (issue 11) one 3-D recursive Newton–Euler pass over the 3.5 s 3-D trial
//! (`long/`, 0.5–4.0 s, 211 samples, 23 coordinates, both feet's measured wrenches) and the
//! whole 3-D pipeline from files. Skips the data-dependent ones when `../shared/data` is absent.

#![allow(clippy::unwrap_used)]

use std::hint::black_box;
use std::path::PathBuf;

use biped_dyn::{Data, Model};
use biped_sizing::{
    Catalogue, Fea, Human3Inputs, HumanInputs, OsimModel, SizingOptions, TreeData, Wrench3,
    body_frame, embedded_record, human_inverse_dynamics, human3_inverse_dynamics,
    inverse_dynamics_series, rnea3, size_robot,
};
use criterion::{Criterion, criterion_group, criterion_main};

fn bench(c: &mut Criterion) {
    let d = PathBuf::from(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../../shared/data/subject01/planar"
    ));
    if d.is_dir() {
        let (osim, ik, grf, xml) = (
            d.join("subject01.osim"),
            d.join("subject01_walk_IK.mot"),
            d.join("subject01_walk_grf.mot"),
            d.join("subject01_walk_grf.xml"),
        );
        let inp = HumanInputs::new(&osim, &ik, &grf, Some(&xml));
        let id = human_inverse_dynamics(&inp, 0.0).unwrap();
        let model = Model::new(&id.human.robot).unwrap();
        let mut data = Data::new(&model);
        let mut out = Vec::with_capacity(id.motion.time.len());
        c.bench_function("inverse_dynamics_pass_2p5s_151_samples", |b| {
            b.iter(|| {
                inverse_dynamics_series(
                    &model,
                    &mut data,
                    black_box(&id.motion),
                    black_box(&id.loads),
                    &mut out,
                )
                .unwrap();
                black_box(out[75][4])
            })
        });
        c.bench_function("human_pipeline_files_to_torques", |b| {
            b.iter(|| {
                human_inverse_dynamics(black_box(&inp), 0.0)
                    .unwrap()
                    .generalised
                    .len()
            })
        });
    } else {
        eprintln!("skipping the subject01 benches: {} not found", d.display());
    }
    let l = d.join("../long");
    if l.is_dir() {
        let (osim, ik, grf, xml) = (
            l.join("subject01_simbody.osim"),
            l.join("subject01_walk1_ik.mot"),
            l.join("subject01_walk1_grf.mot"),
            l.join("subject01_walk1_grf.xml"),
        );
        let inp = Human3Inputs::new(&osim, &ik, &grf, Some(&xml));
        let id = human3_inverse_dynamics(&inp, 0.0).unwrap();
        let m = OsimModel::from_file(&osim).unwrap();
        let (fr, fl) = (
            body_frame(&m, &id.tree, "calcn_r").unwrap(),
            body_frame(&m, &id.tree, "calcn_l").unwrap(),
        );
        let loads: Vec<Vec<Wrench3>> = id
            .time
            .iter()
            .map(|&t| {
                [(&id.grf.right, fr), (&id.grf.left, fl)]
                    .iter()
                    .filter_map(|(f, k)| biped_sizing::human3::wrench_at(&id.grf.time, f, t, *k))
                    .collect()
            })
            .collect();
        let mut data = TreeData::new(&id.tree);
        let mut g = vec![0.0; id.tree.coordinates.len()];
        c.bench_function("rnea3_pass_3p5s_211_samples", |b| {
            b.iter(|| {
                let mut acc = 0.0;
                for (i, w) in loads.iter().enumerate() {
                    rnea3(
                        &id.tree, &mut data, &id.q[i], &id.qd[i], &id.qdd[i], w, &mut g,
                    )
                    .unwrap();
                    acc += g[9];
                }
                black_box(acc)
            })
        });
        c.bench_function("human3_pipeline_files_to_torques", |b| {
            b.iter(|| {
                human3_inverse_dynamics(black_box(&inp), 0.0)
                    .unwrap()
                    .time
                    .len()
            })
        });
    } else {
        eprintln!("skipping the 3-D benches: {} not found", l.display());
    }
    let robot = biped_model::Robot::default_robot().unwrap();
    let opt = SizingOptions {
        safety_factor: 1.4,
        ankle_share: biped_sizing::DEFAULT_ANKLE_SHARE,
        catalogue: Catalogue::default_catalogue().unwrap(),
        fea: Fea {
            torque_nm: 80.0,
            hip_stress_mpa: 37.538,
            knee_stress_mpa: 36.991,
        },
    };
    c.bench_function("robot_sizing_embedded_3_strides_200hz", |b| {
        b.iter(|| {
            let rec = embedded_record(&robot, 200.0, 3).unwrap();
            size_robot(&robot, black_box(&rec), &opt)
                .unwrap()
                .ankle_per_motor_nm
        })
    });
}

criterion_group!(benches, bench);
criterion_main!(benches);
