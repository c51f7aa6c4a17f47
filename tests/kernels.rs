//! Every specialised kernel gives the general kernel's pixels, on every
//! shipped sequence (issue: "plan each scene down to what it requires").

use hilight::plan::{Kernel, SequencePlan};
use hilight::scene;
use hilight::trace::render::Renderer;

#[test]
fn specialised_kernels_match_the_general_one_on_every_sequence() {
    let mut specialised = 0;
    for entry in std::fs::read_dir("sequences").unwrap() {
        let path = entry.unwrap().path();
        let scene = scene::load(&path).unwrap_or_else(|e| panic!("{e}"));
        let plan = SequencePlan::new(&scene).unwrap();
        if plan.kernel == Kernel::General {
            continue;
        }
        specialised += 1;
        let fast = Renderer::new(&scene, plan);
        let general = Renderer::new(&scene, SequencePlan::general(&scene).unwrap());
        for frame in [1, scene.frames.div_ceil(2), scene.frames] {
            let a = fast.render(&fast.plan().frame(&scene, frame));
            let b = general.render(&general.plan().frame(&scene, frame));
            assert_eq!(
                a.alpha,
                b.alpha,
                "{}: coverage, frame {frame}",
                path.display()
            );
            let worst = (a.color.iter().zip(&b.color))
                .flat_map(|(x, y)| (0..3).map(move |c| (x[c], y[c])))
                .map(|(x, y)| (x - y).abs() / x.abs().max(y.abs()).max(1e-30))
                .fold(0f32, f32::max);
            assert!(
                worst <= 1e-6,
                "{}: frame {frame} differs by {worst:e} relative",
                path.display()
            );
        }
    }
    assert!(
        specialised >= 4,
        "the sphere sequences get the specialised kernel"
    );
}
