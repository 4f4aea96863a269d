//! Every FMU's `documentation/index.html` says what a run of it alone shows (issue 18) and
//! lists every variable of its table.

use crane_fmu::models::ALL;
use crane_fmu::package::documentation_html;

#[test]
fn every_fmu_documents_its_run_alone_and_its_variables() {
    for m in ALL {
        assert!(m.run_alone.len() > 20, "{}: run_alone is empty or a stub", m.model_name);
        let h = documentation_html(m);
        assert!(h.contains("<h2>Run alone</h2>"), "{}", m.model_name);
        let esc = m.run_alone.replace('&', "&amp;").replace('<', "&lt;").replace('>', "&gt;").replace('"', "&quot;");
        assert!(h.contains(&esc), "{}: run_alone text missing from the documentation", m.model_name);
        for v in m.variables {
            assert!(h.contains(&format!("<code>{}</code>", v.name)), "{}: variable {} missing", m.model_name, v.name);
        }
    }
}
