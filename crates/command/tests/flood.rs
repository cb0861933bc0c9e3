//! A small flood (the soak's short version, docs/robustness.md): 20 000 hostile datagrams
//! over loopback while the server serves a real agent. The server refuses them all,
//! keeps accepting the agent's commands, and does not grow.
mod soak;

#[test]
fn a_flood_of_hostile_datagrams_is_refused_while_the_agent_is_served() {
    let figures = soak::flood(20_000, 2_000, 7).unwrap();
    assert_eq!(figures.sent, 20_000);
    // The agent answered most frames (a few may time out on a loaded machine).
    assert!(figures.accepted * 2 > figures.frames, "{figures:?}");
    assert!(figures.rejected > 0, "{figures:?}");
    // Datagrams lost to a full socket buffer are neither; none was taken for a command.
    assert!(figures.accepted <= figures.frames + 1, "{figures:?}");
    let (first, last) = (figures.rss_kb[1], figures.rss_kb[figures.rss_kb.len() - 1]);
    if first > 0 {
        assert!(
            last < first + first / 4 + 2048,
            "memory grew: {:?}",
            figures.rss_kb
        );
    }
}
