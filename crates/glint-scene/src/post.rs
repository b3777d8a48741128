/// One effect of a camera's post-process stack. The post-process work adds the variants; each is
/// a plain settings struct with an `enabled` flag.
#[derive(Clone, Debug, PartialEq)]
pub enum PostEffect {}

/// A camera's ordered list of post effects; the order in the list is the order applied.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct PostStack {
    pub effects: Vec<PostEffect>,
}
