"""End-to-end pipelines of the two papers: data -> learners -> trials -> report tables and plots."""
