//! The 3D mechanism panels of `janssen figures` draw only from shipped data: with nothing under
//! `data/dem3d/` each is skipped with its reason (not failed); with the tables present the
//! mobilisation (Fig. 3d) and rotation (SM) figures are drawn and say "Simulated"; a table
//! without its columns is a failure naming the column.

use janssen::figures::mechanism3d::mechanism_figures;

const FW: &str = "# simulated\ndiameter_sigma,fill_height_sigma,depth_lo,depth_hi,seeds,contacts,fw_mean,fw_se,mobilisation_mean,mobilisation_se\n4,10,0,1,2,10,-0.1,0.01,0.5,0.05\n4,10,1,2,2,12,0.1,0.01,0.4,0.04\n4,16,0,1,2,10,-0.1,0.01,0.3,NaN\n";
const BINS: &str = "diameter_sigma,share_lo,share_hi,seeds,contacts,reversed_mean,reversed_se\n4,0.0,0.2,2,10,0.3,0.1\n4,0.2,0.4,2,20,0.25,\n";
const BY_D: &str = "diameter_sigma,fill_heights_sigma,seeds,matched_contacts,rotation_share_mean,rotation_share_se,rotation_dominated_fraction,rotation_dominated_fraction_se,reversed_fraction,reversed_fraction_se,reversed_when_rotation_dominated,reversed_when_rotation_dominated_se,reversed_when_translation_dominated,reversed_when_translation_dominated_se\n4,10,2,30,0.5,0.01,0.4,0.02,0.3,0.02,0.31,0.03,0.29,0.03\n";

#[test]
fn skipped_without_data_made_with_it() {
    let root = tempfile::tempdir().unwrap();
    let out = tempfile::tempdir().unwrap();
    let made = mechanism_figures(root.path(), out.path());
    assert_eq!(made.len(), 3);
    for m in &made {
        let s = m.status.as_ref().expect("a missing input is not a failure");
        assert!(s.starts_with("skipped ("), "{}: {s}", m.file);
    }
    let mech = root.path().join("data/dem3d/mechanism");
    std::fs::create_dir_all(&mech).unwrap();
    std::fs::write(mech.join("fw_profile.csv"), FW).unwrap();
    std::fs::write(mech.join("rotation_bins.csv"), BINS).unwrap();
    std::fs::write(mech.join("rotation_by_diameter.csv"), BY_D).unwrap();
    let made = mechanism_figures(root.path(), out.path());
    for m in &made[1..] {
        let s = m.status.as_ref().unwrap();
        assert!(s.starts_with("made"), "{}: {s}", m.file);
        let svg = std::fs::read_to_string(out.path().join(&m.file)).unwrap();
        assert!(svg.contains("Simulated (3D DEM)"), "{}", m.file);
    }
    std::fs::write(
        mech.join("rotation_bins.csv"),
        "diameter_sigma,share_lo\n4,0\n",
    )
    .unwrap();
    let made = mechanism_figures(root.path(), out.path());
    let e = made[2].status.as_ref().unwrap_err();
    assert!(e.contains("no column 'share_hi'"), "{e}");
}
