//! stub
#[derive(Debug, Clone)]
pub struct Case;
#[derive(Debug, Clone)]
pub struct CaseError;
