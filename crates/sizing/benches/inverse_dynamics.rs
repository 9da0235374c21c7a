//! Benchmarks of biped-sizing: one planar inverse-dynamics pass over the 2.5 s subject01
//! record (151 samples: τ = Dq̈ + Cq̇ + G − J_GRFᵀF_ext, eq. 3.26), the whole human pipeline
//! (read .osim/.mot/.xml, filter, differentiate, inverse dynamics), and the embedded-fixture
//! robot sizing. Skips the data-dependent ones when `../shared/data` is absent.

#![allow(clippy::unwrap_used)]

use std::hint::black_box;
use std::path::PathBuf;

use biped_dyn::{Data, Model};
use biped_sizing::{
    Catalogue, Fea, HumanInputs, SizingOptions, embedded_record, human_inverse_dynamics,
    inverse_dynamics_series, size_robot,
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
    let robot = biped_model::Robot::default_robot().unwrap();
    let opt = SizingOptions {
        safety_factor: 1.4,
        ankle_share: 0.5,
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
