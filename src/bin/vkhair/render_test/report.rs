//! The run's report: one self-contained HTML page (every case's golden, actual and difference
//! images inline, its figures and verdict) and a JUnit XML file (one testcase per case) for CI
//! systems. Both are well-formed XML.

use super::manifest::Manifest;
use super::{Outcome, Verdict};
use base64::Engine as _;
use std::fmt::Write as _;

/// `text` with XML's five special characters escaped (for text and attribute values).
pub fn escape(text: &str) -> String {
    let mut out = String::with_capacity(text.len());
    for c in text.chars() {
        match c {
            '&' => out.push_str("&amp;"),
            '<' => out.push_str("&lt;"),
            '>' => out.push_str("&gt;"),
            '"' => out.push_str("&quot;"),
            '\'' => out.push_str("&apos;"),
            // Control characters other than tab and newlines are not XML.
            c if c.is_control() && !matches!(c, '\t' | '\n' | '\r') => out.push('?'),
            c => out.push(c),
        }
    }
    out
}

fn figures(o: &Outcome) -> String {
    let mut s = match &o.diff {
        Some(d) => format!("mean {:.3}, p99 {}, max {}", d.mean, d.p99, d.max),
        None => "no comparison".into(),
    };
    if let Some(iou) = o.block_iou {
        let _ = write!(s, ", block IoU {iou:.3}");
    }
    s
}

fn status(v: &Verdict) -> (&'static str, &'static str) {
    match v {
        Verdict::Pass => ("pass", "pass"),
        Verdict::Updated => ("updated", "updated"),
        Verdict::Fail(_) => ("FAIL", "fail"),
    }
}

fn image_cell(title: &str, png: Option<&[u8]>) -> String {
    match png {
        Some(bytes) => format!(
            "<figure><img alt=\"{title}\" src=\"data:image/png;base64,{}\"/><figcaption>{title}\
             </figcaption></figure>",
            base64::engine::general_purpose::STANDARD.encode(bytes)
        ),
        None => format!("<figure class=\"none\"><figcaption>no {title}</figcaption></figure>"),
    }
}

/// The HTML report: a summary, then a section per case.
pub fn html(manifest: &Manifest, outcomes: &[Outcome], device: &str) -> String {
    let failed = outcomes
        .iter()
        .filter(|o| matches!(o.verdict, Verdict::Fail(_)))
        .count();
    let mut page = String::new();
    let _ = write!(
        page,
        "<!DOCTYPE html>\n<html xmlns=\"http://www.w3.org/1999/xhtml\" lang=\"en\">\n<head>\
         <meta charset=\"utf-8\"/><title>vkhair test: {name}</title>\n<style>\
         body{{font:14px sans-serif;margin:2em;background:#fafafa}}\
         section{{background:#fff;border:1px solid #ddd;margin:1em 0;padding:1em}}\
         .pass h2{{color:#276827}}.fail h2{{color:#b00020}}.updated h2{{color:#555}}\
         figure{{display:inline-block;margin:0 1em 0 0;vertical-align:top}}\
         img{{max-width:420px;image-rendering:pixelated;border:1px solid #ccc}}\
         td{{padding:0 1em 0 0}}code{{font-size:13px}}\
         </style></head>\n<body>\n<h1>vkhair test: {name}</h1>\n<p>{total} case(s): {passed} \
         passed, {failed} failed, on {device}. Manifest: <code>{path}</code>.</p>\n",
        name = escape(&manifest.stem()),
        total = outcomes.len(),
        passed = outcomes.len() - failed,
        device = escape(device),
        path = escape(&manifest.path.display().to_string()),
    );
    for o in outcomes {
        let (word, class) = status(&o.verdict);
        let why = match &o.verdict {
            Verdict::Fail(why) => format!("<p>{}</p>", escape(why)),
            _ => String::new(),
        };
        let options: String = o
            .options
            .iter()
            .map(|(k, v)| format!("<code>{}</code> = <code>{}</code>; ", escape(k), escape(v)))
            .collect();
        let _ = write!(
            page,
            "<section class=\"{class}\" id=\"{id}\">\n<h2>{word}: {id}</h2>{why}\n<table>\
             <tr><td>figures</td><td>{figures}</td></tr><tr><td>bounds</td><td>{bounds}</td></tr>\
             <tr><td>options</td><td>{options}</td></tr><tr><td>time</td><td>{secs:.1} s</td>\
             </tr></table>\n{golden}{actual}{diff}\n</section>\n",
            id = escape(&o.name),
            figures = escape(&figures(o)),
            bounds = escape(&o.bounds),
            secs = o.seconds,
            golden = image_cell("golden", o.golden.as_deref()),
            actual = image_cell("actual", Some(&o.actual)),
            diff = image_cell("difference (x4)", o.difference.as_deref()),
        );
    }
    page.push_str("</body>\n</html>\n");
    page
}

/// The JUnit XML: one suite named for the manifest, one testcase per case, a `<failure>`
/// with the figures for each failing one.
pub fn junit(manifest: &Manifest, outcomes: &[Outcome], seconds: f64) -> String {
    let failed = outcomes
        .iter()
        .filter(|o| matches!(o.verdict, Verdict::Fail(_)))
        .count();
    let suite = escape(&manifest.stem());
    let mut xml = format!(
        "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n<testsuites name=\"vkhair test\" \
         tests=\"{n}\" failures=\"{failed}\" errors=\"0\" time=\"{seconds:.3}\">\n  <testsuite \
         name=\"{suite}\" tests=\"{n}\" failures=\"{failed}\" errors=\"0\" skipped=\"0\" \
         time=\"{seconds:.3}\">\n",
        n = outcomes.len(),
    );
    for o in outcomes {
        let _ = write!(
            xml,
            "    <testcase name=\"{}\" classname=\"vkhair.{suite}\" time=\"{:.3}\"",
            escape(&o.name),
            o.seconds
        );
        match &o.verdict {
            Verdict::Fail(why) => {
                let _ = write!(
                    xml,
                    ">\n      <failure message=\"{}\">{}; bounds: {}</failure>\n    </testcase>\n",
                    escape(why),
                    escape(&figures(o)),
                    escape(&o.bounds)
                );
            }
            _ => xml.push_str("/>\n"),
        }
    }
    xml.push_str("  </testsuite>\n</testsuites>\n");
    xml
}

#[cfg(test)]
mod tests {
    use super::escape;

    #[test]
    fn escaping_leaves_no_markup() {
        assert_eq!(
            escape(r#"<a href="x">&'</a>"#),
            "&lt;a href=&quot;x&quot;&gt;&amp;&apos;&lt;/a&gt;"
        );
        assert_eq!(escape("tab\tok\u{1}"), "tab\tok?");
    }
}
