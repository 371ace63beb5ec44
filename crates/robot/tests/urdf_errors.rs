//! Bad URDF gives an error naming the element at fault, never a panic; the shipped arm loads.

use trowel_robot::{arm, JointKind, Model, RobotError};

fn link(name: &str) -> String {
    format!(
        r#"<link name="{name}"><inertial><mass value="1"/><inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/></inertial></link>"#
    )
}

fn joint(name: &str, kind: &str, parent: &str, child: &str) -> String {
    format!(
        r#"<joint name="{name}" type="{kind}"><parent link="{parent}"/><child link="{child}"/><axis xyz="0 0 1"/><limit lower="-1" upper="1" effort="1" velocity="1"/></joint>"#
    )
}

fn robot(body: &str) -> Result<Model, RobotError> {
    Model::from_urdf_str(&format!(r#"<robot name="r">{body}</robot>"#))
}

#[test]
fn joints_are_numbered_as_pinocchio_numbers_them() {
    // Pinocchio's URDF parser walks the tree depth-first and visits a link's children in the
    // order of their joint names (urdfdom keeps them in a map by name), whatever the file order.
    // The expected order is written out by hand from that rule.
    let body = format!(
        "{}{}{}{}{}{}{}{}{}",
        link("base"),
        link("z"),
        link("z2"),
        link("m"),
        link("a"),
        joint("jz", "revolute", "base", "z"),
        joint("jm", "prismatic", "base", "m"),
        joint("ja", "revolute", "base", "a"),
        joint("jz2", "revolute", "z", "z2"),
    );
    let m = robot(&body).unwrap();
    let names: Vec<&str> = m.joints.iter().map(|j| j.name.as_str()).collect();
    assert_eq!(names, ["ja", "jm", "jz", "jz2"]);
    // Depth-first, not breadth-first: a subtree comes before the next sibling.
    let body = format!(
        "{}{}{}{}{}{}{}{}{}",
        link("base"),
        link("p"),
        link("q"),
        link("p1"),
        link("q1"),
        joint("b1", "revolute", "base", "p"),
        joint("c1", "revolute", "base", "q"),
        joint("a0", "revolute", "p", "p1"),
        joint("a2", "revolute", "q", "q1"),
    );
    let names: Vec<String> = robot(&body)
        .unwrap()
        .joints
        .into_iter()
        .map(|j| j.name)
        .collect();
    assert_eq!(names, ["b1", "a0", "c1", "a2"]);
    for (k, j) in m.joints.iter().enumerate() {
        assert!(
            j.parent.is_none_or(|p| p < k),
            "a parent precedes its child"
        );
    }
    let q = m
        .q_from(
            &["jz2", "extra_finger", "ja", "jz", "jm"],
            &[4.0, 9.0, 1.0, 3.0, 2.0],
        )
        .unwrap();
    assert_eq!(q, [1.0, 2.0, 3.0, 4.0]);
    assert_eq!(
        m.q_from(&["ja", "jm", "jz"], &[1.0, 2.0, 3.0]),
        Err(RobotError::UnknownJoint("jz2".into()))
    );
    assert_eq!(
        m.q_from(&["ja", "ja", "jm", "jz", "jz2"], &[1.0; 5]),
        Err(RobotError::DuplicateJoint("ja".into()))
    );
}

#[test]
fn each_defect_is_named() {
    let base = link("base");
    let a = link("a");
    assert_eq!(
        robot(&format!(
            "{base}{a}{}",
            joint("j", "revolute", "base", "nowhere")
        )),
        Err(RobotError::UnknownLink {
            joint: "j".into(),
            link: "nowhere".into()
        })
    );
    assert_eq!(
        robot(&format!(
            "{base}{a}{}{}",
            joint("j1", "revolute", "base", "a"),
            joint("j2", "revolute", "base", "a")
        )),
        Err(RobotError::Loop("a".into()))
    );
    assert_eq!(
        robot(&format!(
            "{base}{a}{}{}",
            joint("j1", "revolute", "base", "a"),
            joint("j2", "revolute", "a", "base")
        )),
        Err(RobotError::Loop("base".into()))
    );
    assert!(matches!(robot(&format!("{base}{a}")), Err(RobotError::Roots(r)) if r.len() == 2));
    assert_eq!(
        robot(&format!(
            "{base}<link name=\"a\"/>{}",
            joint("j", "revolute", "base", "a")
        )),
        Err(RobotError::MissingInertial {
            link: "a".into(),
            joint: "j".into()
        })
    );
    // A massless link that carries mass is fine (two revolutes as a universal joint) ...
    let universal = robot(&format!(
        "{base}<link name=\"cross\"/>{}{a}{}",
        joint("j1", "revolute", "base", "cross"),
        joint("j2", "revolute", "cross", "a")
    ))
    .unwrap();
    assert_eq!(universal.nv(), 2);
    // ... but a moving subtree without any mass is refused at its top.
    assert_eq!(
        robot(&format!(
            "{base}<link name=\"cross\"/><link name=\"tip\"/>{}{}",
            joint("j1", "revolute", "base", "cross"),
            joint("j2", "revolute", "cross", "tip")
        )),
        Err(RobotError::MissingInertial {
            link: "cross".into(),
            joint: "j1".into()
        })
    );
    assert!(matches!(
        robot(""),
        Err(RobotError::Parse(_) | RobotError::Roots(_))
    ));
    assert_eq!(
        robot(&format!("{base}{a}{}", joint("j", "floating", "base", "a"))),
        Err(RobotError::UnsupportedJoint {
            joint: "j".into(),
            kind: "floating".into()
        })
    );
    assert_eq!(
        robot(&format!("{base}{a}{}", joint("j", "planar", "base", "a"))),
        Err(RobotError::UnsupportedJoint {
            joint: "j".into(),
            kind: "planar".into()
        })
    );
    let negative = r#"<link name="a"><inertial><mass value="-2"/><inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/></inertial></link>"#;
    assert_eq!(
        robot(&format!(
            "{base}{negative}{}",
            joint("j", "revolute", "base", "a")
        )),
        Err(RobotError::NonPositiveMass {
            link: "a".into(),
            mass: -2.0
        })
    );
    let indefinite = r#"<link name="a"><inertial><mass value="1"/><inertia ixx="0.01" ixy="0.5" ixz="0" iyy="0.01" iyz="0" izz="0.01"/></inertial></link>"#;
    assert!(matches!(
        robot(&format!("{base}{indefinite}{}", joint("j", "revolute", "base", "a"))),
        Err(RobotError::NonPhysicalInertia { link, why: "not positive semidefinite" }) if link == "a"
    ));
    let triangle = r#"<link name="a"><inertial><mass value="1"/><inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.05"/></inertial></link>"#;
    assert!(matches!(
        robot(&format!(
            "{base}{triangle}{}",
            joint("j", "revolute", "base", "a")
        )),
        Err(RobotError::NonPhysicalInertia {
            why: "principal moments violate the triangle inequality",
            ..
        })
    ));
    let zero_axis = r#"<joint name="j" type="revolute"><parent link="base"/><child link="a"/><axis xyz="0 0 0"/><limit lower="-1" upper="1" effort="1" velocity="1"/></joint>"#;
    assert_eq!(
        robot(&format!("{base}{a}{zero_axis}")),
        Err(RobotError::BadAxis("j".into()))
    );
    assert!(
        matches!(robot(&format!("{base}{base}")), Err(RobotError::DuplicateLink(l)) if l == "base")
    );
    assert!(matches!(
        Model::from_urdf_str("<robot><link"),
        Err(RobotError::Parse(_))
    ));
    let missing = Model::from_urdf_file("/nonexistent/arm.urdf");
    assert!(
        matches!(&missing, Err(RobotError::Io { path, source })
            if source.kind() == std::io::ErrorKind::NotFound && path.ends_with("arm.urdf")),
        "{missing:?}"
    );
    let e = missing.unwrap_err();
    let inner = std::error::Error::source(&e).expect("the OS error is the source");
    assert!(inner.downcast_ref::<trowel_robot::IoError>().is_some());
}

#[test]
fn the_shipped_arm_holds_what_its_urdf_says() {
    let (m, brick) = arm::model_with_brick().unwrap();
    assert_eq!(m.nv(), 6);
    assert!(m.joints.iter().all(|j| j.kind == JointKind::Revolute));
    // Links 2.0 + 3.4 + 1.4 + 0.8 + 0.8 + 0.35 kg, the tool stack 0.25 + 0.55 kg and the brick.
    let brick_mass = arm::Brick::paper().mass;
    assert!(
        (m.total_mass() - (9.55 + brick_mass)).abs() < 1e-9,
        "{}",
        m.total_mass()
    );
    assert!(brick_mass > 0.005 && brick_mass < 0.01);
    for name in [
        "load_cell",
        "gripper",
        "gripper_tip",
        "brick_centre",
        "joint3",
        "forearm_link",
    ] {
        assert!(m.frame_id(name).is_ok(), "frame {name}");
    }
    assert_eq!(m.frame_id("brick_centre").unwrap(), brick);
    assert!(matches!(
        m.frame_id("nope"),
        Err(RobotError::UnknownFrame(_))
    ));
    // Reach: the tip above the shoulder in the zero pose, 0.152 + 0.27 + 0.24 + 0.06 + 0.075 +
    // 0.02 + 0.03 + 0.1 m up.
    let mut d = trowel_robot::Data::new(&m);
    trowel_robot::forward_kinematics(&m, &mut d, &[0.0; 6]).unwrap();
    let tip = trowel_robot::frame_placement(&m, &d, m.frame_id("gripper_tip").unwrap()).unwrap();
    assert!((tip.translation.z - 0.947).abs() < 1e-12 && (tip.translation.y - 0.027).abs() < 1e-12);
    assert_eq!(m.joints[2].limits.effort, 60.0);
    assert_eq!(m.joints[0].friction.coulomb, 2.5);
}

#[test]
fn wrong_lengths_are_errors_not_panics() {
    let m = arm::model().unwrap();
    let mut d = trowel_robot::Data::new(&m);
    assert_eq!(
        trowel_robot::rnea(&m, &mut d, &[0.0; 5], &[0.0; 6], &[0.0; 6]).unwrap_err(),
        RobotError::Dimension {
            what: "q",
            got: 5,
            expected: 6
        }
    );
    let mut grown = m.clone();
    grown
        .add_frame("extra", 0, trowel_robot::spatial::Se3::identity())
        .unwrap();
    assert!(matches!(
        trowel_robot::crba(&grown, &mut d, &[0.0; 6]),
        Err(RobotError::Dimension { .. })
    ));
}
