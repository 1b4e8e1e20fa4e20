//! The per-thread "current graph" that operator overloading on [`Expr`] builds into.

use std::cell::RefCell;

use crate::graph::Graph;

thread_local! {
    static CURRENT: RefCell<Option<Graph>> = const { RefCell::new(None) };
}

/// Puts the previous current graph back (and the caller's graph into its `&mut`)
/// when `with_graph` ends, also when its closure unwinds.
struct Restore<'a> {
    caller: &'a mut Graph,
    previous: Option<Graph>,
}

impl Drop for Restore<'_> {
    fn drop(&mut self) {
        let previous = self.previous.take();
        let installed = CURRENT.with(|current| current.replace(previous));
        *self.caller = installed.unwrap_or_default();
    }
}

/// Runs `f` with `graph` installed as this thread's current graph, so that
/// `Expr` operators (`+ - * /`, unary `-`, [`crate::Expr::sin`], …) build into it.
///
/// The graph is moved into a thread-local for the duration of `f` and moved back
/// afterwards (also if `f` panics). Calls nest: an inner `with_graph` installs its
/// own graph and restores the outer one when it returns. Inside `f`, reach the graph
/// itself through [`with_current_graph`].
pub fn with_graph<R>(graph: &mut Graph, f: impl FnOnce() -> R) -> R {
    let taken = std::mem::take(graph);
    let previous = CURRENT.with(|current| current.replace(Some(taken)));
    let _restore = Restore {
        caller: graph,
        previous,
    };
    f()
}

/// Runs `f` on the graph installed by [`with_graph`].
///
/// # Panics
/// If no graph is installed on this thread, or when called re-entrantly from inside
/// another `with_current_graph` closure (e.g. by using an `Expr` operator there):
/// both are programmer errors, not data errors.
pub fn with_current_graph<R>(f: impl FnOnce(&mut Graph) -> R) -> R {
    CURRENT.with(|current| {
        let mut slot = current.borrow_mut();
        match slot.as_mut() {
            Some(graph) => f(graph),
            None => panic!("symbolic::Expr operator used outside symbolic::with_graph"),
        }
    })
}

/// [`Graph::begin_section`] on the graph installed by [`with_graph`]; does nothing when
/// none is installed (numeric runs of generic code).
pub fn begin_section(label: impl FnOnce() -> String) {
    CURRENT.with(|current| {
        if let Ok(mut slot) = current.try_borrow_mut() {
            if let Some(graph) = slot.as_mut() {
                graph.begin_section(&label());
            }
        }
    });
}
