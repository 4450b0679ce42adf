//! How build.rs names the commit corral is built from: the commit, `-dirty` for a changed tree, `unknown` when git cannot say.
//!
//! build.rs includes this file (`#[path]`), so it uses nothing from the
//! crate; the library compiles it too, so its rules are unit-tested.

/// What git answered while corral was built.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct GitAnswers {
    /// Whether the source tree holds a `.git` entry.
    pub checkout_present: bool,
    /// `git rev-parse --short=12 HEAD`, or `None` when git failed.
    pub head: Option<String>,
    /// `git status --porcelain --untracked-files=no`, or `None` when git
    /// failed (for example a checkout git refuses for its ownership).
    pub status: Option<String>,
}

/// The text recorded as the build's commit: `None` outside a git checkout;
/// `unknown` when git could not name the commit; the commit with
/// `-unknown` when git named it but could not say whether the tree had
/// changed; `-dirty` when it had; the bare commit only when git said the
/// tree was clean.
pub fn commit_stamp(answers: &GitAnswers) -> Option<String> {
    if !answers.checkout_present {
        return None;
    }
    let Some(commit) = answers.head.as_deref().filter(|c| !c.is_empty()) else {
        return Some("unknown".to_owned());
    };
    Some(match answers.status.as_deref() {
        None => format!("{commit}-unknown"),
        Some(status) if status.trim().is_empty() => commit.to_owned(),
        Some(_) => format!("{commit}-dirty"),
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn answers(head: Option<&str>, status: Option<&str>) -> GitAnswers {
        GitAnswers {
            checkout_present: true,
            head: head.map(str::to_owned),
            status: status.map(str::to_owned),
        }
    }

    #[test]
    fn a_status_git_cannot_give_is_unknown_never_clean() {
        assert_eq!(
            commit_stamp(&answers(Some("abc123"), None)).as_deref(),
            Some("abc123-unknown")
        );
    }

    #[test]
    fn a_checkout_git_refuses_is_unknown_not_outside_git() {
        assert_eq!(
            commit_stamp(&answers(None, None)).as_deref(),
            Some("unknown")
        );
        assert_eq!(
            commit_stamp(&answers(Some(""), Some(""))).as_deref(),
            Some("unknown")
        );
    }

    #[test]
    fn clean_and_changed_trees_are_told_apart() {
        assert_eq!(
            commit_stamp(&answers(Some("abc123"), Some(""))).as_deref(),
            Some("abc123")
        );
        assert_eq!(
            commit_stamp(&answers(Some("abc123"), Some(" M src/lib.rs\n"))).as_deref(),
            Some("abc123-dirty")
        );
    }

    #[test]
    fn outside_a_checkout_there_is_no_commit() {
        let outside = GitAnswers {
            checkout_present: false,
            head: None,
            status: None,
        };
        assert_eq!(commit_stamp(&outside), None);
    }
}
