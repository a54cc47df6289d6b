//! The shape of the kinematic tree: its leaves (the links that end a chain, such as hands,
//! feet and wheels) and the joints of the chain from the root to each link.

use super::{LinkId, Model};

impl Model {
    /// The leaves of the tree: the links that are no other link's parent, in the order of
    /// [`Model::links`].
    pub fn leaf_links(&self) -> Vec<LinkId> {
        let mut has_child = vec![false; self.links().len()];
        for id in self.link_ids() {
            if let Some(parent) = self.link_parent(id) {
                has_child[parent.index()] = true;
            }
        }
        self.link_ids()
            .filter(|id| !has_child[id.index()])
            .collect()
    }

    /// The names of the actuated joints of the chain from the root to `link`, root first
    /// (the joints of [`Model::support`]).
    pub fn chain_joint_names(&self, link: LinkId) -> Vec<&str> {
        self.support(link)
            .into_iter()
            .map(|i| self.joints()[i].name.as_str())
            .collect()
    }
}

#[cfg(test)]
mod tests {
    use std::path::Path;

    use crate::kinematics::{BaseKind, Model};

    /// A torso with two two-joint arms, a fixed head and a fixed sensor on the left hand.
    const TWO_ARMS: &str = r#"<robot name="two_arms">
      <link name="torso"/>
      <link name="head"/>
      <link name="r_upper"/> <link name="r_hand"/>
      <link name="l_upper"/> <link name="l_hand"/> <link name="l_sensor"/>
      <joint name="neck" type="fixed"><parent link="torso"/><child link="head"/></joint>
      <joint name="r_shoulder" type="revolute"><parent link="torso"/><child link="r_upper"/>
        <axis xyz="0 1 0"/><limit lower="-1" upper="1" effort="1" velocity="1"/></joint>
      <joint name="r_elbow" type="revolute"><parent link="r_upper"/><child link="r_hand"/>
        <origin xyz="0 0 -0.3"/><axis xyz="0 1 0"/>
        <limit lower="-1" upper="1" effort="1" velocity="1"/></joint>
      <joint name="l_shoulder" type="continuous"><parent link="torso"/><child link="l_upper"/>
        <axis xyz="0 1 0"/></joint>
      <joint name="l_elbow" type="prismatic"><parent link="l_upper"/><child link="l_hand"/>
        <axis xyz="0 0 1"/><limit lower="0" upper="0.1" effort="1" velocity="1"/></joint>
      <joint name="l_mount" type="fixed"><parent link="l_hand"/><child link="l_sensor"/></joint>
    </robot>"#;

    #[test]
    fn the_leaves_are_the_links_without_children_with_their_chains_from_the_root() {
        let model =
            Model::from_urdf_str(TWO_ARMS, Path::new("two_arms.urdf"), BaseKind::Fixed).unwrap();
        let leaves: Vec<(&str, Vec<&str>)> = model
            .leaf_links()
            .into_iter()
            .map(|id| (model.link(id).name.as_str(), model.chain_joint_names(id)))
            .collect();
        let mut sorted = leaves.clone();
        sorted.sort();
        assert_eq!(
            sorted,
            [
                ("head", vec![]),
                ("l_sensor", vec!["l_shoulder", "l_elbow"]),
                ("r_hand", vec!["r_shoulder", "r_elbow"]),
            ]
        );
        // In the order of the model's links.
        let order: Vec<usize> = model
            .leaf_links()
            .into_iter()
            .map(|id| model.link_ids().position(|l| l == id).unwrap())
            .collect();
        assert!(order.windows(2).all(|w| w[0] < w[1]), "{order:?}");
        // The root of a one-link robot is its only leaf.
        let one = Model::from_urdf_str(
            r#"<robot name="one"><link name="base"/></robot>"#,
            Path::new("one.urdf"),
            BaseKind::Floating,
        )
        .unwrap();
        let leaves: Vec<&str> = one
            .leaf_links()
            .into_iter()
            .map(|id| one.link(id).name.as_str())
            .collect();
        assert_eq!(leaves, ["base"]);
    }
}
