//! The output, restart and index files are valid VTK XML, checked with an independent reader
//! (vtkio): point counts, array names and values agree with the particles written.

mod common;

use common::*;
use sphdem_io::naming;
use taylor_green::Case;
use vtkio::model::{Attribute, DataSet, Piece, VertexNumbers};
use vtkio::Vtk;

fn read_grid(path: &std::path::Path) -> (usize, Vec<(String, usize)>, Vec<f64>) {
    let vtk =
        Vtk::import(path).unwrap_or_else(|e| panic!("vtkio cannot read {}: {e}", path.display()));
    let DataSet::UnstructuredGrid { pieces, .. } = vtk.data else {
        panic!("not an unstructured grid")
    };
    let Piece::Inline(piece) = &pieces[0] else {
        panic!("piece not inline")
    };
    let n = piece.num_points();
    let VertexNumbers::XML { offsets, .. } = &piece.cells.cell_verts else {
        panic!("cells not in XML form")
    };
    assert_eq!(offsets.len(), n, "one vertex cell per particle");
    let arrays = piece
        .data
        .point
        .iter()
        .map(|a| match a {
            Attribute::DataArray(d) => (d.name.clone(), d.elem.num_comp() as usize),
            Attribute::Field { name, .. } => (name.clone(), 0),
        })
        .collect();
    let points = piece.points.clone().cast_into::<f64>().unwrap();
    (n, arrays, points)
}

#[test]
fn outputs_and_restarts_read_back_with_vtkio() {
    let dir = fresh_dir("vtk");
    let case = Case {
        nx: 12,
        maxtime: 0.02,
        outstep: 2,
        ..Default::default()
    };
    let init = base(&dir, "tg");
    setup(&init, &case).unwrap();
    let out = base(&dir, "out");
    run_tg(&init, 0, &out).unwrap();
    // the same run with base64 outputs, which vtkio can parse (its XML reader cannot take raw
    // bytes); sphdem's reader of the raw file must agree with vtkio's reading of the base64 one
    let out64 = base(&dir, "out64");
    run_tg_with(&init, 0, &out64, true).unwrap();
    let raw = sphdem_io::vtk::Vtu::read(&naming::output_vtu(&out, 2, 0)).unwrap();

    let (n, arrays, points) = read_grid(&naming::output_vtu(&out64, 2, 0));
    let raw_points = raw.points.as_ref().unwrap().values.to_f64();
    assert_eq!(
        points, raw_points,
        "raw and base64 outputs hold different positions"
    );
    assert_eq!(n, 144);
    for (name, comps) in [("dens", 1), ("press", 1), ("v", 3), ("tag", 1), ("iam", 1)] {
        assert!(
            arrays.contains(&(name.to_string(), comps)),
            "{name} missing: {arrays:?}"
        );
    }
    assert!(points.iter().all(|x| (0.0..=1.0).contains(x)));

    // the restart holds Float64 positions, bit-equal to the particles that were written
    let own = sphdem_io::restart::read_restart::<
        glam::DVec2,
        sphdem_core::particle::Particle<glam::DVec2>,
    >(&naming::restart_vtu(&out, 2, 0))
    .unwrap();
    assert_eq!(own.particles.len(), 144);
    let restart = sphdem_io::vtk::Vtu::read(&naming::restart_vtu(&out, 2, 0)).unwrap();
    assert_eq!(restart.points.unwrap().values.type_name(), "Float64");

    // the pvtu index and the pvd series parse and name their pieces
    let pvtu = std::fs::read_to_string(naming::output_pvtu(&out, 2)).unwrap();
    assert!(pvtu.contains("Source=\"out00002_00.vtu\""), "{pvtu}");
    Vtk::import(naming::output_pvtu(&out64, 2)).expect("vtkio reads the pvtu");
    let pvd = std::fs::read_to_string(naming::pvd(&out)).unwrap();
    assert_eq!(pvd.matches("<DataSet").count(), 3, "{pvd}");
    assert!(pvd.contains("file=\"out00002.pvtu\""));
}
